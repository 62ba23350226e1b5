<?xml version="1.0" encoding="UTF-8"?>
<!--
  OSP Interface Specification (OSP-IS 1.0) of the HeadingReference FMU: its
  variables grouped by physical quantity, so that system structures can connect
  whole groups (OspSystemStructure.xml: <VariableGroupConnection>). Units refer
  to the unit definitions of the FMU's modelDescription.xml.
-->
<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
  <VariableGroups>
    <!-- Desired course ψ_d with its derivatives r_d, a_d (outputs). -->
    <Generic name="course_reference">
      <AngularVelocity name="yaw_rate_desired">
        <Variable ref="yaw_rate_desired" unit="rad/s"/>
      </AngularVelocity>
      <AngularDisplacement name="heading_desired">
        <Variable ref="heading_desired" unit="rad"/>
      </AngularDisplacement>
      <AngularAcceleration name="yaw_accel_desired">
        <Variable ref="yaw_accel_desired" unit="rad/s2"/>
      </AngularAcceleration>
    </Generic>
    <!-- Commanded course, filtered into ψ_d in mode 2 (input). -->
    <AngularDisplacement name="heading_setpoint">
      <Variable ref="heading_setpoint" unit="rad"/>
    </AngularDisplacement>
  </VariableGroups>
</OspModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<!--
  OSP Interface Specification (OSP-IS 1.0) of the CourseController FMU: its
  variables grouped by physical quantity, so that system structures can connect
  whole groups (OspSystemStructure.xml: <VariableGroupConnection>). Units refer
  to the unit definitions of the FMU's modelDescription.xml.

  The two Generic groups mirror those of NomotoShip (ship_state) and
  HeadingReference (course_reference) member by member: libcosim connects the
  nested groups of two Generic groups pairwise in document order.
-->
<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
  <VariableGroups>
    <!-- Desired course ψ_d with its derivatives r_d, a_d (inputs). -->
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
    <!-- Measured ship motion r, ψ, δ (inputs). -->
    <Generic name="ship_state">
      <AngularVelocity name="yaw_rate">
        <Variable ref="yaw_rate" unit="rad/s"/>
      </AngularVelocity>
      <AngularDisplacement name="heading">
        <Variable ref="heading" unit="rad"/>
      </AngularDisplacement>
      <AngularDisplacement name="rudder_angle">
        <Variable ref="rudder_angle" unit="rad"/>
      </AngularDisplacement>
    </Generic>
    <!-- Commanded rudder angle δ_c(t_k), direct feedthrough (output). -->
    <AngularDisplacement name="rudder_command">
      <Variable ref="rudder_command" unit="rad"/>
    </AngularDisplacement>
  </VariableGroups>
</OspModelDescription>

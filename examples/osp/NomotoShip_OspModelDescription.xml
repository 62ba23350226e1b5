<?xml version="1.0" encoding="UTF-8"?>
<!--
  OSP Interface Specification (OSP-IS 1.0) of the NomotoShip FMU: its variables
  grouped by physical quantity, so that system structures can connect whole
  groups (OspSystemStructure.xml: <VariableGroupConnection>). Units refer to the
  unit definitions of the FMU's modelDescription.xml.

  libcosim finds this file as <modelName>_OspModelDescription.xml beside the
  .fmu (build.rs copies it into target/fmu/) or beside the system structure.
  Group names are unique in the file (OSP-IS); the element order is the one
  the OSP-IS schema prescribes (AngularVelocity before AngularDisplacement).
-->
<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
  <VariableGroups>
    <!-- The measured motion the course controller feeds back: r, ψ, δ (outputs). -->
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
    <!-- External yaw disturbance w in units of r (input). -->
    <AngularVelocity name="yaw_disturbance">
      <Variable ref="yaw_disturbance" unit="rad/s"/>
    </AngularVelocity>
    <!-- Commanded rudder angle δ_c, held over a step (input). -->
    <AngularDisplacement name="rudder_command">
      <Variable ref="rudder_command" unit="rad"/>
    </AngularDisplacement>
  </VariableGroups>
</OspModelDescription>

<?xml version="1.0" encoding="utf-8"?>
<!--
  The paper scenario of Luo & Cong (2016), SPEC §4, as an Open Simulation
  Platform system structure for libcosim (cosim-cli, libcosimpy):

      CosimExecution.from_osp_config_file("examples/osp/OspSystemStructure.xml")

  The same three FMUs, connections and values as helmsman's built-in scenario
  (src/scenario.rs, examples/paper.toml). The FMUs are those of the release
  build (target/fmu/); the paths below are relative to this file.

  Connections are OSP-IS variable-group connections: the groups are declared
  in <Model>_OspModelDescription.xml (beside each .fmu in target/fmu/, and in
  this folder, both of which libcosim searches). libcosim expands each pair of
  groups member by member, nested groups in document order, into the seven
  variable connections of the paper scenario:

      reference.course_reference → controller.course_reference
          heading_desired, yaw_rate_desired, yaw_accel_desired
      ship.ship_state → controller.ship_state
          heading, yaw_rate, rudder_angle
      controller.rudder_command → ship.rudder_command

  Every FMU start value already is the paper scenario; the key ones are stated
  here anyway so that the file documents the experiment. Times are in seconds;
  libcosim converts them to integer nanoseconds (0.01 s = 10 000 000 ns). Its
  fixed-step algorithm steps all FMUs in parallel and passes outputs on after
  the step (Jacobi coupling, one step of lag through the controller's direct
  feedthrough); at initialisation it propagates the connections to a fixed
  point, so the first step already sees δ_c(0) computed from ψ(0), ψ_d(0).
-->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.01</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="ship" source="../../target/fmu/NomotoShip.fmu" stepSize="0.01">
      <InitialValues>
        <!-- ψ(0) = 10°, r(0) = 0, δ(0) = 0 -->
        <InitialValue variable="heading_start"><Real value="0.17453292519943295"/></InitialValue>
        <InitialValue variable="yaw_rate_start"><Real value="0.0"/></InitialValue>
        <InitialValue variable="rudder_angle_start"><Real value="0.0"/></InitialValue>
        <!-- c_r = -2: the open-loop unstable ship of the paper -->
        <InitialValue variable="modeling_error_yaw_rate"><Real value="-2.0"/></InitialValue>
        <!-- disturbance pulse 1.5 °/s for 50 s <= t < 51 s -->
        <InitialValue variable="disturbance_amplitude"><Real value="0.026179938779914945"/></InitialValue>
        <InitialValue variable="disturbance_start"><Real value="50.0"/></InitialValue>
        <InitialValue variable="disturbance_end"><Real value="51.0"/></InitialValue>
        <!-- no steering-gear limits -->
        <InitialValue variable="rudder_limit_enabled"><Boolean value="false"/></InitialValue>
        <InitialValue variable="rudder_rate_limit_enabled"><Boolean value="false"/></InitialValue>
        <InitialValue variable="internal_step"><Real value="0.01"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="controller" source="../../target/fmu/CourseController.fmu" stepSize="0.01">
      <InitialValues>
        <!-- law 1: SVM + L2-gain, with the paper's gains and PSO result -->
        <InitialValue variable="law"><Integer value="1"/></InitialValue>
        <InitialValue variable="lambda"><Real value="0.1"/></InitialValue>
        <InitialValue variable="lambda1"><Real value="2.0"/></InitialValue>
        <InitialValue variable="lambda2"><Real value="2.0"/></InitialValue>
        <InitialValue variable="sigma"><Real value="0.4356"/></InitialValue>
        <InitialValue variable="eps1"><Real value="0.1"/></InitialValue>
        <InitialValue variable="eps2"><Real value="0.1"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="reference" source="../../target/fmu/HeadingReference.fmu" stepSize="0.01">
      <InitialValues>
        <!-- harmonic ψ_d = 10°·sin(2πt / 100 s) -->
        <InitialValue variable="mode"><Integer value="1"/></InitialValue>
        <InitialValue variable="amplitude"><Real value="0.17453292519943295"/></InitialValue>
        <InitialValue variable="period"><Real value="100.0"/></InitialValue>
        <InitialValue variable="offset"><Real value="0.0"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableGroupConnection>
      <VariableGroup simulator="reference" name="course_reference"/>
      <VariableGroup simulator="controller" name="course_reference"/>
    </VariableGroupConnection>
    <VariableGroupConnection>
      <VariableGroup simulator="ship" name="ship_state"/>
      <VariableGroup simulator="controller" name="ship_state"/>
    </VariableGroupConnection>
    <VariableGroupConnection>
      <VariableGroup simulator="controller" name="rudder_command"/>
      <VariableGroup simulator="ship" name="rudder_command"/>
    </VariableGroupConnection>
  </Connections>
</OspSystemStructure>

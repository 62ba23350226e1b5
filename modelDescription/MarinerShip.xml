<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MarinerShip" guid="{a0d04c8f-37f4-5a0e-a15e-f6394c7c1d1f}" description="Mariner-class cargo vessel: 3-DOF nonlinear manoeuvring model with rudder servo (MSS mariner.m)" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MarinerShip" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit s="-1" m="1"/>
      <DisplayUnit name="kn" factor="1.9438444924406046"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (on by default)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (on by default)"/>
    <Category name="logCalls" description="Every FMI call with its arguments (debug trace)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.05"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="rudder_command" valueReference="1" description="Commanded rudder angle δ_c, helm sign: &gt; 0 turns to starboard (held over a step; clamped to ±rudder_limit)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="heading" valueReference="3" description="Measured heading: ψ clockwise from North, unwrapped, plus the wave yaw ψ_w and sensor noise when enabled" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="yaw_rate" valueReference="4" description="Measured yaw rate: r = ψ&apos; (&gt; 0: bow swings to starboard), plus ψ̇_w when the waves are on" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rudder_angle" valueReference="5" description="Actual rudder angle δ, helm sign (the same sign as rudder_command)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="north" valueReference="7" description="North position x of the body origin (3.7 m ahead of the CG)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="east" valueReference="8" description="East position y of the body origin" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="surge_speed" valueReference="9" description="Total surge speed u = U0 + Δu" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="kn"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="sway_speed" valueReference="10" description="Sway speed v (&gt; 0: to starboard)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="kn"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="speed" valueReference="11" description="Total speed U = √(u² + v²)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="kn"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="course_over_ground" valueReference="12" description="Course over ground χ = ψ + atan2(v, u), unwrapped like ψ" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="U0" valueReference="20" description="Nominal speed U0: the self-propelled equilibrium built into the model (no engine input)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="kn" min="0" start="7.7175"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="heading_start" valueReference="21" description="Initial heading ψ(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="yaw_rate_start" valueReference="22" description="Initial yaw rate r(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="rudder_angle_start" valueReference="23" description="Initial rudder angle δ(0), helm sign, within ±rudder_limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="surge_speed_perturbation_start" valueReference="24" description="Initial Δu(0) = u(0) − U0 (0: sailing at U0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="kn" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="sway_speed_start" valueReference="25" description="Initial sway speed v(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="kn" start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="north_start" valueReference="26" description="Initial North position x(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="east_start" valueReference="27" description="Initial East position y(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="rudder_limit" valueReference="28" description="Rudder angle limit δ_max of the steering gear (40° in the source)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="1.5707963267948966" start="0.6981317007977318"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="rudder_rate_limit" valueReference="29" description="Rudder rate limit δ&apos;_max of the steering gear (5 °/s in the source)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.08726646259971647"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="internal_step" valueReference="30" description="Largest internal RK4 step; any communication step is cut into equal sub-steps" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="wave_enabled" valueReference="40" description="Add the first-order wave yaw ψ_w (K_w·s/(s² + 2λω₀s + ω₀²) on white noise) to heading and yaw_rate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="wave_peak_frequency" valueReference="41" description="Peak frequency ω₀ of the wave spectrum, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.8"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="wave_damping" valueReference="42" description="Relative damping λ of the wave-response filter, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="wave_intensity" valueReference="43" description="White-noise intensity K_w·σ in rad·s^-1/2 (ψ_w RMS = K_w·σ/√(4λω₀)), ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="wave_seed" valueReference="44" description="Seed of the wave and sensor noise (same seed, same sea)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="heading_noise" valueReference="45" description="Standard deviation σ_v of the heading sensor&apos;s noise (0: none), ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="heading_low_frequency" valueReference="46" description="Low-frequency heading ψ of the manoeuvring model (without waves and noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="wave_heading" valueReference="47" description="Wave-frequency yaw ψ_w now (0 when the waves are off)" causality="local" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="yaw_accel" valueReference="6" description="Yaw acceleration r&apos; at the current state and input" causality="local" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="29" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="13 23 24 25 26 27 28"/>
      <Unknown index="4" dependencies="14 23 24 25 26 27"/>
      <Unknown index="5" dependencies="15"/>
      <Unknown index="6" dependencies="18"/>
      <Unknown index="7" dependencies="19"/>
      <Unknown index="8" dependencies="12 16"/>
      <Unknown index="9" dependencies="17"/>
      <Unknown index="10" dependencies="12 16 17"/>
      <Unknown index="11" dependencies="12 13 16 17"/>
      <Unknown index="29" dependencies="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MarinerShip" instantiationToken="{7756bd43-8949-5533-81ad-680b3bb5895a}" description="Mariner-class cargo vessel: 3-DOF nonlinear manoeuvring model with rudder servo (MSS mariner.m)" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="MarinerShip" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error (on by default)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal (on by default)"/>
    <Category name="logCalls" description="Every FMI call with its arguments (debug trace)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.05"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="rudder_command" valueReference="1" description="Commanded rudder angle δ_c, helm sign: &gt; 0 turns to starboard (held over a step; clamped to ±rudder_limit)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="heading" valueReference="3" description="Measured heading: ψ clockwise from North, unwrapped, plus the wave yaw ψ_w and sensor noise when enabled" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_rate" valueReference="4" description="Measured yaw rate: r = ψ&apos; (&gt; 0: bow swings to starboard), plus ψ̇_w when the waves are on" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="rudder_angle" valueReference="5" description="Actual rudder angle δ, helm sign (the same sign as rudder_command)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="north" valueReference="7" description="North position x of the body origin (3.7 m ahead of the CG)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="east" valueReference="8" description="East position y of the body origin" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="surge_speed" valueReference="9" description="Total surge speed u = U0 + Δu" causality="output" variability="continuous" initial="calculated" unit="m/s" displayUnit="kn"/>
    <Float64 name="sway_speed" valueReference="10" description="Sway speed v (&gt; 0: to starboard)" causality="output" variability="continuous" initial="calculated" unit="m/s" displayUnit="kn"/>
    <Float64 name="speed" valueReference="11" description="Total speed U = √(u² + v²)" causality="output" variability="continuous" initial="calculated" unit="m/s" displayUnit="kn"/>
    <Float64 name="course_over_ground" valueReference="12" description="Course over ground χ = ψ + atan2(v, u), unwrapped like ψ" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="U0" valueReference="20" description="Nominal speed U0: the self-propelled equilibrium built into the model (no engine input)" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="kn" min="0" start="7.7175"/>
    <Float64 name="heading_start" valueReference="21" description="Initial heading ψ(0)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="yaw_rate_start" valueReference="22" description="Initial yaw rate r(0)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="rudder_angle_start" valueReference="23" description="Initial rudder angle δ(0), helm sign, within ±rudder_limit" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="surge_speed_perturbation_start" valueReference="24" description="Initial Δu(0) = u(0) − U0 (0: sailing at U0)" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="kn" start="0"/>
    <Float64 name="sway_speed_start" valueReference="25" description="Initial sway speed v(0)" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="kn" start="0"/>
    <Float64 name="north_start" valueReference="26" description="Initial North position x(0)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="east_start" valueReference="27" description="Initial East position y(0)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="rudder_limit" valueReference="28" description="Rudder angle limit δ_max of the steering gear (40° in the source)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" max="1.5707963267948966" start="0.6981317007977318"/>
    <Float64 name="rudder_rate_limit" valueReference="29" description="Rudder rate limit δ&apos;_max of the steering gear (5 °/s in the source)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.08726646259971647"/>
    <Float64 name="internal_step" valueReference="30" description="Largest internal RK4 step; any communication step is cut into equal sub-steps" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0.05"/>
    <Boolean name="wave_enabled" valueReference="40" description="Add the first-order wave yaw ψ_w (K_w·s/(s² + 2λω₀s + ω₀²) on white noise) to heading and yaw_rate" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="wave_peak_frequency" valueReference="41" description="Peak frequency ω₀ of the wave spectrum, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.8"/>
    <Float64 name="wave_damping" valueReference="42" description="Relative damping λ of the wave-response filter, &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.1"/>
    <Float64 name="wave_intensity" valueReference="43" description="White-noise intensity K_w·σ in rad·s^-1/2 (ψ_w RMS = K_w·σ/√(4λω₀)), ≥ 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.01"/>
    <Int32 name="wave_seed" valueReference="44" description="Seed of the wave and sensor noise (same seed, same sea)" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="heading_noise" valueReference="45" description="Standard deviation σ_v of the heading sensor&apos;s noise (0: none), ≥ 0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="heading_low_frequency" valueReference="46" description="Low-frequency heading ψ of the manoeuvring model (without waves and noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="wave_heading" valueReference="47" description="Wave-frequency yaw ψ_w now (0 when the waves are off)" causality="local" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_accel" valueReference="6" description="Yaw acceleration r&apos; at the current state and input" causality="local" variability="continuous" unit="rad/s2" displayUnit="deg/s2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="21 40 41 42 43 44 45"/>
    <InitialUnknown valueReference="4" dependencies="22 40 41 42 43 44"/>
    <InitialUnknown valueReference="5" dependencies="23"/>
    <InitialUnknown valueReference="7" dependencies="26"/>
    <InitialUnknown valueReference="8" dependencies="27"/>
    <InitialUnknown valueReference="9" dependencies="20 24"/>
    <InitialUnknown valueReference="10" dependencies="25"/>
    <InitialUnknown valueReference="11" dependencies="20 24 25"/>
    <InitialUnknown valueReference="12" dependencies="20 21 24 25"/>
    <InitialUnknown valueReference="46" dependencies="21"/>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="NomotoShip" instantiationToken="{c6b02609-6891-595e-99c0-751327372dfb}" description="First-order nonlinear Nomoto ship with rudder servo, modelling error and disturbance (Luo &amp; Cong 2016, eq. 3-5)" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="NomotoShip" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s2/rad2">
      <BaseUnit s="2" rad="-2"/>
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
  <DefaultExperiment startTime="0" stopTime="150" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="rudder_command" valueReference="1" description="Commanded rudder angle δ_c (held over a step)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="yaw_disturbance" valueReference="2" description="External yaw disturbance w, added to the built-in pulse" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="heading" valueReference="3" description="Measured heading: ψ, plus the wave yaw ψ_w and sensor noise when enabled" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_rate" valueReference="4" description="Measured yaw rate: r = ψ&apos;, plus the wave yaw rate ψ̇_w when enabled" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="rudder_angle" valueReference="5" description="Rudder angle δ" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="K" valueReference="10" description="Rudder gain K of the Nomoto model" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="-0.95"/>
    <Float64 name="T" valueReference="11" description="Time constant T of the Nomoto model" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="10.31"/>
    <Float64 name="alpha" valueReference="12" description="Coefficient α of the cubic yaw-rate term" causality="parameter" variability="fixed" initial="exact" unit="s2/rad2" start="81.75"/>
    <Float64 name="T_E" valueReference="13" description="Rudder servo time constant T_E" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.72"/>
    <Float64 name="heading_start" valueReference="14" description="Initial heading ψ(0)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.17453292519943295"/>
    <Float64 name="yaw_rate_start" valueReference="15" description="Initial yaw rate r(0)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="rudder_angle_start" valueReference="16" description="Initial rudder angle δ(0)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="modeling_error_heading" valueReference="17" description="Modelling error coefficient c_ψ of Δ = c_ψ·ψ + c_r·r + c_r3·r³" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="0"/>
    <Float64 name="modeling_error_yaw_rate" valueReference="18" description="Modelling error coefficient c_r (−2: open-loop unstable ship)" causality="parameter" variability="fixed" initial="exact" start="-2"/>
    <Float64 name="modeling_error_yaw_rate3" valueReference="19" description="Modelling error coefficient c_r3" causality="parameter" variability="fixed" initial="exact" unit="s2/rad2" start="0"/>
    <Float64 name="disturbance_amplitude" valueReference="20" description="Amplitude of the built-in rectangular disturbance pulse" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" start="0.026179938779914945"/>
    <Float64 name="disturbance_start" valueReference="21" description="Time the pulse switches on (inclusive)" causality="parameter" variability="fixed" initial="exact" unit="s" start="50"/>
    <Float64 name="disturbance_end" valueReference="22" description="Time the pulse switches off (exclusive)" causality="parameter" variability="fixed" initial="exact" unit="s" start="51"/>
    <Float64 name="rudder_limit" valueReference="23" description="Rudder angle limit δ_max (when enabled)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.6108652381980153"/>
    <Float64 name="rudder_rate_limit" valueReference="24" description="Rudder rate limit δ&apos;_max (when enabled)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.04014257279586958"/>
    <Float64 name="internal_step" valueReference="25" description="Largest internal RK4 step; any communication step is cut into equal sub-steps" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0.01"/>
    <Boolean name="rudder_limit_enabled" valueReference="26" description="Limit the rudder angle to ±rudder_limit" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="rudder_rate_limit_enabled" valueReference="27" description="Limit the rudder rate to ±rudder_rate_limit" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="wave_enabled" valueReference="40" description="Add the first-order wave yaw ψ_w (K_w·s/(s² + 2λω₀s + ω₀²) on white noise) to heading and yaw_rate" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="wave_peak_frequency" valueReference="41" description="Peak frequency ω₀ of the wave spectrum, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.8"/>
    <Float64 name="wave_damping" valueReference="42" description="Relative damping λ of the wave-response filter, &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.1"/>
    <Float64 name="wave_intensity" valueReference="43" description="White-noise intensity K_w·σ in rad·s^-1/2 (ψ_w RMS = K_w·σ/√(4λω₀)), ≥ 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.01"/>
    <Int32 name="wave_seed" valueReference="44" description="Seed of the wave and sensor noise (same seed, same sea)" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="heading_noise" valueReference="45" description="Standard deviation σ_v of the heading sensor&apos;s noise (0: none), ≥ 0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="heading_low_frequency" valueReference="46" description="Low-frequency heading ψ of the manoeuvring model (without waves and noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="wave_heading" valueReference="47" description="Wave-frequency yaw ψ_w now (0 when the waves are off)" causality="local" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_accel" valueReference="6" description="Yaw acceleration r&apos; at the current time and inputs" causality="local" variability="continuous" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="total_disturbance" valueReference="7" description="Disturbance w acting now: input plus pulse" causality="local" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="14 40 41 42 43 44 45"/>
    <InitialUnknown valueReference="4" dependencies="15 40 41 42 43 44"/>
    <InitialUnknown valueReference="5" dependencies="16"/>
    <InitialUnknown valueReference="46" dependencies="14"/>
  </ModelStructure>
</fmiModelDescription>

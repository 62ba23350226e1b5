<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="NomotoShip" guid="{e683f460-6d5a-53ab-b203-eab822c90273}" description="First-order nonlinear Nomoto ship with rudder servo, modelling error and disturbance (Luo &amp; Cong 2016, eq. 3-5)" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="NomotoShip" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (on by default)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (on by default)"/>
    <Category name="logCalls" description="Every FMI call with its arguments (debug trace)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="150" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="rudder_command" valueReference="1" description="Commanded rudder angle δ_c (held over a step)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="yaw_disturbance" valueReference="2" description="External yaw disturbance w, added to the built-in pulse" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="heading" valueReference="3" description="Measured heading: ψ, plus the wave yaw ψ_w and sensor noise when enabled" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="yaw_rate" valueReference="4" description="Measured yaw rate: r = ψ&apos;, plus the wave yaw rate ψ̇_w when enabled" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="rudder_angle" valueReference="5" description="Rudder angle δ" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="K" valueReference="10" description="Rudder gain K of the Nomoto model" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="-0.95"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="T" valueReference="11" description="Time constant T of the Nomoto model" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="10.31"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="alpha" valueReference="12" description="Coefficient α of the cubic yaw-rate term" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s2/rad2" start="81.75"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="T_E" valueReference="13" description="Rudder servo time constant T_E" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.72"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="heading_start" valueReference="14" description="Initial heading ψ(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="yaw_rate_start" valueReference="15" description="Initial yaw rate r(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="rudder_angle_start" valueReference="16" description="Initial rudder angle δ(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="modeling_error_heading" valueReference="17" description="Modelling error coefficient c_ψ of Δ = c_ψ·ψ + c_r·r + c_r3·r³" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="modeling_error_yaw_rate" valueReference="18" description="Modelling error coefficient c_r (−2: open-loop unstable ship)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="modeling_error_yaw_rate3" valueReference="19" description="Modelling error coefficient c_r3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s2/rad2" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="disturbance_amplitude" valueReference="20" description="Amplitude of the built-in rectangular disturbance pulse" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.026179938779914945"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="disturbance_start" valueReference="21" description="Time the pulse switches on (inclusive)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="50"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="disturbance_end" valueReference="22" description="Time the pulse switches off (exclusive)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="51"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="rudder_limit" valueReference="23" description="Rudder angle limit δ_max (when enabled)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="rudder_rate_limit" valueReference="24" description="Rudder rate limit δ&apos;_max (when enabled)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.04014257279586958"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="internal_step" valueReference="25" description="Largest internal RK4 step; any communication step is cut into equal sub-steps" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="rudder_limit_enabled" valueReference="26" description="Limit the rudder angle to ±rudder_limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="rudder_rate_limit_enabled" valueReference="27" description="Limit the rudder rate to ±rudder_rate_limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="wave_enabled" valueReference="40" description="Add the first-order wave yaw ψ_w (K_w·s/(s² + 2λω₀s + ω₀²) on white noise) to heading and yaw_rate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="wave_peak_frequency" valueReference="41" description="Peak frequency ω₀ of the wave spectrum, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.8"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="wave_damping" valueReference="42" description="Relative damping λ of the wave-response filter, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="wave_intensity" valueReference="43" description="White-noise intensity K_w·σ in rad·s^-1/2 (ψ_w RMS = K_w·σ/√(4λω₀)), ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="wave_seed" valueReference="44" description="Seed of the wave and sensor noise (same seed, same sea)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="heading_noise" valueReference="45" description="Standard deviation σ_v of the heading sensor&apos;s noise (0: none), ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="heading_low_frequency" valueReference="46" description="Low-frequency heading ψ of the manoeuvring model (without waves and noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="wave_heading" valueReference="47" description="Wave-frequency yaw ψ_w now (0 when the waves are off)" causality="local" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="yaw_accel" valueReference="6" description="Yaw acceleration r&apos; at the current time and inputs" causality="local" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="total_disturbance" valueReference="7" description="Disturbance w acting now: input plus pulse" causality="local" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="31" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="11 25 26 27 28 29 30"/>
      <Unknown index="5" dependencies="12 25 26 27 28 29"/>
      <Unknown index="6" dependencies="13"/>
      <Unknown index="31" dependencies="11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="HeadingReference" instantiationToken="{7486b46c-3cb4-56fd-9ade-762c56aa62d2}" description="Desired heading with consistent yaw rate and acceleration: harmonic or a filtered course change" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="HeadingReference" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s2/rad2">
      <BaseUnit s="2" rad="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit s="-1" m="1"/>
      <DisplayUnit name="kn" factor="1.9438444924406046"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Float64 name="heading_setpoint" valueReference="1" description="Commanded course (mode 2), filtered into ψ_d" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="heading_desired" valueReference="2" description="Desired heading ψ_d" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_rate_desired" valueReference="3" description="Desired yaw rate r_d = ψ_d&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="yaw_accel_desired" valueReference="4" description="Desired yaw acceleration a_d = ψ_d&apos;&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="amplitude" valueReference="11" description="Mode 1: amplitude A of ψ_d = offset + A·sin(2πt/P)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.17453292519943295"/>
    <Float64 name="period" valueReference="12" description="Mode 1: period P, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="100"/>
    <Float64 name="offset" valueReference="13" description="Mode 1: mean heading ψ_0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_n" valueReference="14" description="Mode 2: natural frequency of the reference filter, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.1"/>
    <Float64 name="zeta_n" valueReference="15" description="Mode 2: relative damping of the reference filter, &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" start="1"/>
    <Float64 name="max_yaw_rate" valueReference="16" description="Mode 2: limit of |r_d|, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.017453292519943295"/>
    <Float64 name="max_yaw_accel" valueReference="17" description="Mode 2: limit of |a_d|, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" displayUnit="deg/s2" min="0" start="0.003490658503988659"/>
    <Float64 name="heading_start" valueReference="18" description="Mode 2: initial ψ_d" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Int32 name="mode" valueReference="10" description="1 = harmonic (paper scenario), 2 = setpoint through the reference filter, 3 = as 2 with limits from the ship and steering gear, 4 = turn to the setpoint at the preset rate_of_turn, 5 = turn at the preset turn_radius (rate = speed/turn_radius)" causality="parameter" variability="fixed" initial="exact" min="1" max="5" start="1"/>
    <Float64 name="ship_K" valueReference="20" description="Mode 3: the ship&apos;s rudder gain K (only |K| matters), ≠ 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="-0.95"/>
    <Float64 name="ship_T" valueReference="21" description="Mode 3: the ship&apos;s time constant T, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="10.31"/>
    <Float64 name="ship_alpha" valueReference="22" description="Mode 3: the ship&apos;s cubic coefficient α, ≥ 0" causality="parameter" variability="fixed" initial="exact" unit="s2/rad2" min="0" start="81.75"/>
    <Float64 name="rudder_limit" valueReference="23" description="Mode 3: rudder angle limit δ_max of the steering gear, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.6108652381980153"/>
    <Float64 name="rudder_rate_limit" valueReference="24" description="Mode 3: rudder rate limit of the steering gear, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.04014257279586958"/>
    <Float64 name="rudder_margin" valueReference="25" description="Mode 3: share ρ ∈ (0, 1] of the rudder limits the reference may use" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.5"/>
    <Float64 name="limit_yaw_rate" valueReference="30" description="Rate limit r_max in force (mode 3: eq. R1)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="limit_yaw_accel" valueReference="31" description="Acceleration limit a_max in force (mode 3: eq. R2)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="limit_yaw_jerk" valueReference="32" description="Jerk limit j_max in force (mode 3: eq. R3; else 1e300, none)" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="speed" valueReference="40" description="Mode 5: the ship&apos;s speed U over ground, e.g. MarinerShip&apos;s speed output (rate of turn U/turn_radius)" causality="input" variability="continuous" unit="m/s" displayUnit="kn" min="0" start="0"/>
    <Float64 name="rate_of_turn" valueReference="41" description="Mode 4: preset rate of turn of a course change, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.008726646259971648"/>
    <Float64 name="turn_radius" valueReference="42" description="Mode 5: preset turning radius R of a course change, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="1000"/>
    <Float64 name="preset_rate_of_turn" valueReference="43" description="Rate of turn in force: mode 4 rate_of_turn, mode 5 speed/turn_radius, else 0" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="43" dependencies="40"/>
    <InitialUnknown valueReference="2" dependencies="10 11 12 13 18"/>
    <InitialUnknown valueReference="3" dependencies="10 11 12 13 18"/>
    <InitialUnknown valueReference="4" dependencies="10 11 12 13 18"/>
    <InitialUnknown valueReference="30" dependencies="10 16 17 20 21 22 23 24 25 41"/>
    <InitialUnknown valueReference="31" dependencies="10 16 17 20 21 22 23 24 25 41"/>
    <InitialUnknown valueReference="32" dependencies="10 16 17 20 21 22 23 24 25 41"/>
    <InitialUnknown valueReference="43" dependencies="10 40 41 42"/>
  </ModelStructure>
</fmiModelDescription>

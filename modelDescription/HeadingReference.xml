<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HeadingReference" guid="{525a6edd-26fc-5520-bd6e-bbdf73b36f3e}" description="Desired heading with consistent yaw rate and acceleration: harmonic or a filtered course change" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HeadingReference" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="heading_setpoint" valueReference="1" description="Commanded course (mode 2), filtered into ψ_d" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="heading_desired" valueReference="2" description="Desired heading ψ_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="yaw_rate_desired" valueReference="3" description="Desired yaw rate r_d = ψ_d&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="yaw_accel_desired" valueReference="4" description="Desired yaw acceleration a_d = ψ_d&apos;&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="amplitude" valueReference="11" description="Mode 1: amplitude A of ψ_d = offset + A·sin(2πt/P)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="period" valueReference="12" description="Mode 1: period P, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="100"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="offset" valueReference="13" description="Mode 1: mean heading ψ_0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="omega_n" valueReference="14" description="Mode 2: natural frequency of the reference filter, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="zeta_n" valueReference="15" description="Mode 2: relative damping of the reference filter, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="max_yaw_rate" valueReference="16" description="Mode 2: limit of |r_d|, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.017453292519943295"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="max_yaw_accel" valueReference="17" description="Mode 2: limit of |a_d|, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" start="0.003490658503988659"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="heading_start" valueReference="18" description="Mode 2: initial ψ_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="mode" valueReference="10" description="1 = harmonic (paper scenario), 2 = setpoint through the reference filter, 3 = as 2 with limits from the ship and steering gear, 4 = turn to the setpoint at the preset rate_of_turn, 5 = turn at the preset turn_radius (rate = speed/turn_radius)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="ship_K" valueReference="20" description="Mode 3: the ship&apos;s rudder gain K (only |K| matters), ≠ 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="-0.95"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="ship_T" valueReference="21" description="Mode 3: the ship&apos;s time constant T, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="10.31"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="ship_alpha" valueReference="22" description="Mode 3: the ship&apos;s cubic coefficient α, ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s2/rad2" min="0" start="81.75"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="rudder_limit" valueReference="23" description="Mode 3: rudder angle limit δ_max of the steering gear, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="rudder_rate_limit" valueReference="24" description="Mode 3: rudder rate limit of the steering gear, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.04014257279586958"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="rudder_margin" valueReference="25" description="Mode 3: share ρ ∈ (0, 1] of the rudder limits the reference may use" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.5"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="limit_yaw_rate" valueReference="30" description="Rate limit r_max in force (mode 3: eq. R1)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="limit_yaw_accel" valueReference="31" description="Acceleration limit a_max in force (mode 3: eq. R2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="limit_yaw_jerk" valueReference="32" description="Jerk limit j_max in force (mode 3: eq. R3; else 1e300, none)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="speed" valueReference="40" description="Mode 5: the ship&apos;s speed U over ground, e.g. MarinerShip&apos;s speed output (rate of turn U/turn_radius)" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="kn" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="rate_of_turn" valueReference="41" description="Mode 4: preset rate of turn of a course change, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.008726646259971648"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="turn_radius" valueReference="42" description="Mode 5: preset turning radius R of a course change, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="1000"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="preset_rate_of_turn" valueReference="43" description="Rate of turn in force: mode 4 rate_of_turn, mode 5 speed/turn_radius, else 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="27" dependencies="24"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="6 7 8 13 14"/>
      <Unknown index="4" dependencies="6 7 8 13 14"/>
      <Unknown index="5" dependencies="6 7 8 13 14"/>
      <Unknown index="21" dependencies="11 12 14 15 16 17 18 19 20 25"/>
      <Unknown index="22" dependencies="11 12 14 15 16 17 18 19 20 25"/>
      <Unknown index="23" dependencies="11 12 14 15 16 17 18 19 20 25"/>
      <Unknown index="27" dependencies="14 24 25 26"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

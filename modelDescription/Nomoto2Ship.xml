<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Nomoto2Ship" guid="{e5f629d4-a511-559e-afbc-0b19dec771df}" description="Nomoto&apos;s second-order linear ship with a first-order rudder servo and optional steering-gear limits" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Nomoto2Ship" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (on by default)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (on by default)"/>
    <Category name="logCalls" description="Every FMI call with its arguments (debug trace)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.01"/>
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
    <ScalarVariable name="heading" valueReference="2" description="Heading ψ" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="yaw_rate" valueReference="3" description="Yaw rate r = ψ&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rudder_angle" valueReference="4" description="Rudder angle δ" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="K" valueReference="10" description="Rudder gain K" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.2"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="T1" valueReference="11" description="Time constant T1, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="30"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="T2" valueReference="12" description="Time constant T2, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="T3" valueReference="13" description="Zero time constant T3, ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="T_E" valueReference="14" description="Rudder servo time constant T_E, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="heading_start" valueReference="15" description="Initial heading ψ(0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="rudder_limit_enabled" valueReference="16" description="Limit the rudder angle to ±rudder_limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="rudder_limit" valueReference="17" description="Rudder angle limit δ_max (when enabled), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="rudder_rate_limit_enabled" valueReference="18" description="Limit the rudder rate to ±rudder_rate_limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="rudder_rate_limit" valueReference="19" description="Rudder rate limit δ&apos;_max (when enabled), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.04014257279586958"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="internal_step" valueReference="20" description="Largest internal RK4 step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.01"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="11"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Nomoto2Ship" instantiationToken="{680ead05-5f11-518a-be93-78acff78f35c}" description="Nomoto&apos;s second-order linear ship with a first-order rudder servo and optional steering-gear limits" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Nomoto2Ship" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error (on by default)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal (on by default)"/>
    <Category name="logCalls" description="Every FMI call with its arguments (debug trace)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="rudder_command" valueReference="1" description="Commanded rudder angle δ_c (held over a step)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="heading" valueReference="2" description="Heading ψ" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_rate" valueReference="3" description="Yaw rate r = ψ&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="rudder_angle" valueReference="4" description="Rudder angle δ" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="K" valueReference="10" description="Rudder gain K" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="0.2"/>
    <Float64 name="T1" valueReference="11" description="Time constant T1, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="30"/>
    <Float64 name="T2" valueReference="12" description="Time constant T2, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="5"/>
    <Float64 name="T3" valueReference="13" description="Zero time constant T3, ≥ 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="10"/>
    <Float64 name="T_E" valueReference="14" description="Rudder servo time constant T_E, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="1"/>
    <Float64 name="heading_start" valueReference="15" description="Initial heading ψ(0)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Boolean name="rudder_limit_enabled" valueReference="16" description="Limit the rudder angle to ±rudder_limit" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="rudder_limit" valueReference="17" description="Rudder angle limit δ_max (when enabled), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.6108652381980153"/>
    <Boolean name="rudder_rate_limit_enabled" valueReference="18" description="Limit the rudder rate to ±rudder_rate_limit" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="rudder_rate_limit" valueReference="19" description="Rudder rate limit δ&apos;_max (when enabled), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.04014257279586958"/>
    <Float64 name="internal_step" valueReference="20" description="Largest internal RK4 step" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0.01"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies="15"/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>

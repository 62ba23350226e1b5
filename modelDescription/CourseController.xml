<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CourseController" guid="{75d38674-aec0-574b-a0b1-6d8ae0a10857}" description="Ship course-keeping controller of Luo &amp; Cong (2016): SVM + L2-gain, PD, SVM + inverse dynamic compensation, and a saturation-aware SVM + L2-gain law" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="CourseController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="heading_desired" valueReference="1" description="Desired heading ψ_d" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="yaw_rate_desired" valueReference="2" description="Desired yaw rate r_d = ψ_d&apos;" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="yaw_accel_desired" valueReference="3" description="Desired yaw acceleration a_d = ψ_d&apos;&apos;" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="heading" valueReference="4" description="Measured heading ψ" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="yaw_rate" valueReference="5" description="Measured yaw rate r" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="rudder_angle" valueReference="6" description="Measured rudder angle δ" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="rudder_command" valueReference="10" description="Commanded rudder angle δ_c(t_k)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="alpha1" valueReference="11" description="Lagrangian factor α&apos;_1 of the ζ channel (eq. 33)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="alpha2" valueReference="12" description="Lagrangian factor α&apos;_2 of the ζ channel (eq. 33)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="beta1" valueReference="13" description="Lagrangian factor β&apos;_1 of the ξ channel (eq. 33)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="beta2" valueReference="14" description="Lagrangian factor β&apos;_2 of the ξ channel (eq. 33)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="e" valueReference="15" description="Heading error e = ψ_d − ψ" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="zeta" valueReference="16" description="Filtered error ζ = ė + λ·e (eq. 14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="xi" valueReference="17" description="Virtual-control error ξ = δ_d − δ (eq. 16)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="V1" valueReference="18" description="Lyapunov function V1 = ½e² + ½T·ζ² + ½T_E·ξ² (eq. 19)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="delta_d" valueReference="19" description="Virtual control δ_d (desired rudder angle, eq. 16)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="lambda" valueReference="20" description="λ of ζ = ė + λ·e (eq. 14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" start="0.1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="lambda1" valueReference="21" description="λ1, gain of the ζ channel (eq. 30)" causality="parameter" variability="tunable" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="lambda2" valueReference="22" description="λ2, gain of the ξ channel (eq. 30)" causality="parameter" variability="tunable" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="sigma" valueReference="23" description="σ, width of the Gaussian kernel (eq. 46), &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.4356"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="eps1" valueReference="24" description="ε1, learning rate of the tuning law (eq. 33)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="eps2" valueReference="25" description="ε2, leakage rate of the tuning law (eq. 33)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="k1" valueReference="26" description="k1, heading-error gain of the PD law (eq. 50)" causality="parameter" variability="tunable" initial="exact">
      <Real start="5"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="k2" valueReference="27" description="k2, yaw-rate-error gain of the PD law (eq. 50)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="50"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="mu1" valueReference="28" description="μ1, L2-gain attenuation level (eq. 51), &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.25"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="r2" valueReference="29" description="r2, weight of ė in the evaluation signal (eq. 51)" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="K" valueReference="30" description="Nominal rudder gain K of the design model" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" start="-0.95"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="T" valueReference="31" description="Nominal time constant T of the design model" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="10.31"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="alpha" valueReference="32" description="Nominal cubic coefficient α of the design model" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s2/rad2" start="81.75"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="T_E" valueReference="33" description="Nominal rudder servo time constant T_E" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="0.72"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="command_limit" valueReference="34" description="Clamp of δ_c when command_limit_enabled" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="svm_enabled" valueReference="40" description="Include the SVM terms Σα&apos;k and Σβ&apos;k (false: ablation)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="literal_pd_sign" valueReference="41" description="PD as printed (+k1·e + k2·ė): positive feedback for K &lt; 0, diverges" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="literal_zeta_in_command" valueReference="42" description="Eq. (30)/(31) as printed: λ2·T_E·ζ instead of the ξ the stability proof needs" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="command_limit_enabled" valueReference="43" description="Clamp δ_c to ±command_limit" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="law" valueReference="50" description="Control law: 1 = SVM + L2-gain, 2 = PD, 3 = SVM + inverse dynamic compensation, 4 = SVM + L2-gain with command filters (saturation-aware)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="svm_dictionary" valueReference="44" description="Support vectors: false = x(k−1), x(k−2) of [e, ė] (eq. 48); true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="svm_term_alpha" valueReference="60" description="SVM term Σα&apos;·k of the heading channel" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="svm_term_beta" valueReference="61" description="SVM term Σβ&apos;·k of the servo channel" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="delta_filtered" valueReference="62" description="Law 4: filtered desired rudder δ_f (C6); else δ_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="chi1" valueReference="63" description="Law 4: compensating signal χ1 (C7)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="chi2" valueReference="64" description="Law 4: compensating signal χ2 (C7)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="yaw_rate_command" valueReference="65" description="Law 4: filtered yaw-rate command r_c (C2); else r_d + λe" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="svm_rate_scale" valueReference="70" description="r_s, yaw-rate scale of the SVM dictionary, &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.05"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="svm_accel_scale" valueReference="71" description="a_s, yaw-acceleration scale of the SVM dictionary, &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0.005"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="filter_rudder_limit" valueReference="72" description="Law 4: magnitude limit M of the rudder command filter" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.5585053606381855"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="filter_rudder_rate_limit" valueReference="73" description="Law 4: rate limit R of the rudder command filter" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.03490658503988659"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="filter_omega" valueReference="74" description="Law 4: natural frequency ω_f of the command filters, &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" start="10"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="filter_margin" valueReference="75" description="Law 4: share ρ ∈ (0, 1] of M, R the yaw-rate command may use" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.8"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="heading_weight" valueReference="76" description="Law 4: weight w &gt; 0 of the heading term of the Lyapunov function (C10)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.35"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="rudder_limit_commanded" valueReference="80" description="Indication: |rudder_command| &gt;= command_limit (the command is clamped, or asks for the stop)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="rudder_limit_reached" valueReference="81" description="Indication: measured |rudder_angle| &gt;= 0.999·command_limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="off_heading_alarm" valueReference="82" description="Alarm: |heading_desired − heading| &gt; off_heading_limit at every sample for at least off_heading_delay" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="off_heading_limit" valueReference="83" description="Heading error beyond which the off-heading alarm counts, &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0.08726646259971647"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="off_heading_delay" valueReference="84" description="Time the heading error must stay beyond off_heading_limit before the alarm" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0" start="30"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="law4_lambda1" valueReference="85" description="Law 4: λ1 of its yaw-rate stage, c2 = λ1·T + 1/(4μ1²) (C5)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="law4_mu1" valueReference="86" description="Law 4: L2-gain attenuation level μ1 (C11), &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" start="2"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="law4_eps1" valueReference="87" description="Law 4: learning rate ε1 of its tuning law (C12)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="law4_svm_dictionary" valueReference="88" description="Law 4: support vectors, true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s], false = x(k−1), x(k−2) (eq. 48)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="wave_filter_enabled" valueReference="90" description="Wave filter: the law acts on the low-frequency heading and yaw rate estimated from the measured ones (passive observer after Fossen &amp; Strand 1999)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="wave_filter_peak_frequency" valueReference="91" description="Wave filter: peak frequency ω₀ of its wave model (the notch), &gt; wave_filter_bandwidth" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.8"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="wave_filter_damping" valueReference="92" description="Wave filter: relative damping λ of its wave model, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="wave_filter_notch_damping" valueReference="93" description="Wave filter: relative damping ζ_n of the notch, &gt; wave_filter_damping" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="wave_filter_bandwidth" valueReference="94" description="Wave filter: bandwidth ω_o of the low-frequency estimate (triple pole of the heading, rate and bias errors), &lt; wave_filter_peak_frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="wave_filter_rate_gain" valueReference="95" description="Wave filter: gain l_r of the correction of r̂ from the measured yaw rate, ≥ 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="heading_estimate" valueReference="96" description="Wave filter: estimated low-frequency heading ψ̂ the law acts on (the measured heading when the filter is off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="yaw_rate_estimate" valueReference="97" description="Wave filter: estimated low-frequency yaw rate r̂ the law acts on (the measured yaw rate when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="wave_heading_estimate" valueReference="98" description="Wave filter: estimated wave-frequency yaw ψ̂_w (0 when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="yaw_bias_estimate" valueReference="99" description="Wave filter: estimated bias b̂ of T·r&apos; + b = K·δ (the yaw damping, model error and slow disturbances; 0 when off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="wave_filter_derive_gains" valueReference="100" description="Wave filter: true = bandwidth sqrt(wave_filter_peak_frequency / T) and rate gain 1/T from the nominal T (wave_filter_bandwidth and wave_filter_rate_gain unused), false = those two as set" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="law4_lambda" valueReference="101" description="Law 4: rate λ_h of its heading stage beyond law4_knee (C1); below it, lambda" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="law4_knee" valueReference="102" description="Law 4: heading error up to which its heading stage keeps the rate lambda (C1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0.004363323129985824"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="law4_deceleration_share" valueReference="103" description="Law 4: share of the yaw-rate filter&apos;s acceleration limit a_max its heading stage may ask for to stop a turn (C1), &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="law4_sigma" valueReference="104" description="Law 4: kernel width σ of its SVM in place of sigma (with the dictionary in the normalised units of [r/r_s, ṙ_c/a_s]), &gt; 0" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" start="0.6"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="law4_wave_eps1" valueReference="105" description="Law 4: learning rate ε1 of its tuning law (C12) with the wave filter on, in place of law4_eps1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="0.05"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="2 3 4 5 6 7"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="2 5"/>
      <Unknown index="14" dependencies="2 3 5 6"/>
      <Unknown index="15" dependencies="2 3 4 5 6 7"/>
      <Unknown index="16" dependencies="2 3 4 5 6 7"/>
      <Unknown index="17" dependencies="2 3 4 5 6 7"/>
      <Unknown index="39" dependencies="2 3 4 5 6 7"/>
      <Unknown index="40" dependencies="2 3 4 5 6 7"/>
      <Unknown index="41" dependencies="2 3 4 5 6 7"/>
      <Unknown index="42" dependencies="2 3 4 5 6 7"/>
      <Unknown index="43" dependencies="2 3 4 5 6 7"/>
      <Unknown index="44" dependencies="2 3 4 5 6 7"/>
      <Unknown index="52" dependencies="2 3 4 5 6 7"/>
      <Unknown index="53" dependencies="7"/>
      <Unknown index="54" dependencies="2 5"/>
      <Unknown index="67" dependencies="5 6 7"/>
      <Unknown index="68" dependencies="5 6 7"/>
      <Unknown index="69" dependencies="5 6 7"/>
      <Unknown index="70" dependencies="5 6 7"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="14" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="15" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="16" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="17" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="39" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="40" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="41" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="42" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="43" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="44" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="52" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="53" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="54" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="67" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="68" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="69" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
      <Unknown index="70" dependencies="2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 45 46 47 48 49 50 51 55 56 57 58 59 60 61 62 63 64 65 66"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

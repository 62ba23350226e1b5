<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CourseController" instantiationToken="{2b7f7d94-b403-5b7d-886d-cd5db4dfdc6e}" description="Ship course-keeping controller of Luo &amp; Cong (2016): SVM + L2-gain, PD, SVM + inverse dynamic compensation, and a saturation-aware SVM + L2-gain law" author="helmsman project" version="0.1.0" generationTool="helmsman fmi2 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="CourseController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="heading_desired" valueReference="1" description="Desired heading ψ_d" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="yaw_rate_desired" valueReference="2" description="Desired yaw rate r_d = ψ_d&apos;" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="yaw_accel_desired" valueReference="3" description="Desired yaw acceleration a_d = ψ_d&apos;&apos;" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="heading" valueReference="4" description="Measured heading ψ" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="yaw_rate" valueReference="5" description="Measured yaw rate r" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="rudder_angle" valueReference="6" description="Measured rudder angle δ" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="rudder_command" valueReference="10" description="Commanded rudder angle δ_c(t_k)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="alpha1" valueReference="11" description="Lagrangian factor α&apos;_1 of the ζ channel (eq. 33)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="alpha2" valueReference="12" description="Lagrangian factor α&apos;_2 of the ζ channel (eq. 33)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="beta1" valueReference="13" description="Lagrangian factor β&apos;_1 of the ξ channel (eq. 33)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="beta2" valueReference="14" description="Lagrangian factor β&apos;_2 of the ξ channel (eq. 33)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="e" valueReference="15" description="Heading error e = ψ_d − ψ" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="zeta" valueReference="16" description="Filtered error ζ = ė + λ·e (eq. 14)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="xi" valueReference="17" description="Virtual-control error ξ = δ_d − δ (eq. 16)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="V1" valueReference="18" description="Lyapunov function V1 = ½e² + ½T·ζ² + ½T_E·ξ² (eq. 19)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="delta_d" valueReference="19" description="Virtual control δ_d (desired rudder angle, eq. 16)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="lambda" valueReference="20" description="λ of ζ = ė + λ·e (eq. 14)" causality="parameter" variability="tunable" initial="exact" unit="1/s" start="0.1"/>
    <Float64 name="lambda1" valueReference="21" description="λ1, gain of the ζ channel (eq. 30)" causality="parameter" variability="tunable" initial="exact" start="2"/>
    <Float64 name="lambda2" valueReference="22" description="λ2, gain of the ξ channel (eq. 30)" causality="parameter" variability="tunable" initial="exact" start="2"/>
    <Float64 name="sigma" valueReference="23" description="σ, width of the Gaussian kernel (eq. 46), &gt; 0" causality="parameter" variability="tunable" initial="exact" start="0.4356"/>
    <Float64 name="eps1" valueReference="24" description="ε1, learning rate of the tuning law (eq. 33)" causality="parameter" variability="tunable" initial="exact" start="0.1"/>
    <Float64 name="eps2" valueReference="25" description="ε2, leakage rate of the tuning law (eq. 33)" causality="parameter" variability="tunable" initial="exact" start="0.1"/>
    <Float64 name="k1" valueReference="26" description="k1, heading-error gain of the PD law (eq. 50)" causality="parameter" variability="tunable" initial="exact" start="5"/>
    <Float64 name="k2" valueReference="27" description="k2, yaw-rate-error gain of the PD law (eq. 50)" causality="parameter" variability="tunable" initial="exact" unit="s" start="50"/>
    <Float64 name="mu1" valueReference="28" description="μ1, L2-gain attenuation level (eq. 51), &gt; 0" causality="parameter" variability="tunable" initial="exact" start="0.25"/>
    <Float64 name="r2" valueReference="29" description="r2, weight of ė in the evaluation signal (eq. 51)" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K" valueReference="30" description="Nominal rudder gain K of the design model" causality="parameter" variability="tunable" initial="exact" unit="1/s" start="-0.95"/>
    <Float64 name="T" valueReference="31" description="Nominal time constant T of the design model" causality="parameter" variability="tunable" initial="exact" unit="s" start="10.31"/>
    <Float64 name="alpha" valueReference="32" description="Nominal cubic coefficient α of the design model" causality="parameter" variability="tunable" initial="exact" unit="s2/rad2" start="81.75"/>
    <Float64 name="T_E" valueReference="33" description="Nominal rudder servo time constant T_E" causality="parameter" variability="tunable" initial="exact" unit="s" start="0.72"/>
    <Float64 name="command_limit" valueReference="34" description="Clamp of δ_c when command_limit_enabled" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" start="0.6108652381980153"/>
    <Boolean name="svm_enabled" valueReference="40" description="Include the SVM terms Σα&apos;k and Σβ&apos;k (false: ablation)" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Boolean name="literal_pd_sign" valueReference="41" description="PD as printed (+k1·e + k2·ė): positive feedback for K &lt; 0, diverges" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="literal_zeta_in_command" valueReference="42" description="Eq. (30)/(31) as printed: λ2·T_E·ζ instead of the ξ the stability proof needs" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="command_limit_enabled" valueReference="43" description="Clamp δ_c to ±command_limit" causality="parameter" variability="tunable" initial="exact" start="false"/>
    <Int32 name="law" valueReference="50" description="Control law: 1 = SVM + L2-gain, 2 = PD, 3 = SVM + inverse dynamic compensation, 4 = SVM + L2-gain with command filters (saturation-aware)" causality="parameter" variability="fixed" initial="exact" min="1" max="4" start="1"/>
    <Boolean name="svm_dictionary" valueReference="44" description="Support vectors: false = x(k−1), x(k−2) of [e, ė] (eq. 48); true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s]" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="svm_term_alpha" valueReference="60" description="SVM term Σα&apos;·k of the heading channel" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="svm_term_beta" valueReference="61" description="SVM term Σβ&apos;·k of the servo channel" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="delta_filtered" valueReference="62" description="Law 4: filtered desired rudder δ_f (C6); else δ_d" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="chi1" valueReference="63" description="Law 4: compensating signal χ1 (C7)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="chi2" valueReference="64" description="Law 4: compensating signal χ2 (C7)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="yaw_rate_command" valueReference="65" description="Law 4: filtered yaw-rate command r_c (C2); else r_d + λe" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="svm_rate_scale" valueReference="70" description="r_s, yaw-rate scale of the SVM dictionary, &gt; 0" causality="parameter" variability="tunable" initial="exact" unit="rad/s" displayUnit="deg/s" start="0.05"/>
    <Float64 name="svm_accel_scale" valueReference="71" description="a_s, yaw-acceleration scale of the SVM dictionary, &gt; 0" causality="parameter" variability="tunable" initial="exact" unit="rad/s2" displayUnit="deg/s2" start="0.005"/>
    <Float64 name="filter_rudder_limit" valueReference="72" description="Law 4: magnitude limit M of the rudder command filter" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" start="0.5585053606381855"/>
    <Float64 name="filter_rudder_rate_limit" valueReference="73" description="Law 4: rate limit R of the rudder command filter" causality="parameter" variability="tunable" initial="exact" unit="rad/s" displayUnit="deg/s" start="0.03490658503988659"/>
    <Float64 name="filter_omega" valueReference="74" description="Law 4: natural frequency ω_f of the command filters, &gt; 0" causality="parameter" variability="tunable" initial="exact" unit="1/s" start="10"/>
    <Float64 name="filter_margin" valueReference="75" description="Law 4: share ρ ∈ (0, 1] of M, R the yaw-rate command may use" causality="parameter" variability="tunable" initial="exact" start="0.8"/>
    <Float64 name="heading_weight" valueReference="76" description="Law 4: weight w &gt; 0 of the heading term of the Lyapunov function (C10)" causality="parameter" variability="tunable" initial="exact" start="0.35"/>
    <Boolean name="rudder_limit_commanded" valueReference="80" description="Indication: |rudder_command| &gt;= command_limit (the command is clamped, or asks for the stop)" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="rudder_limit_reached" valueReference="81" description="Indication: measured |rudder_angle| &gt;= 0.999·command_limit" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="off_heading_alarm" valueReference="82" description="Alarm: |heading_desired − heading| &gt; off_heading_limit at every sample for at least off_heading_delay" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="off_heading_limit" valueReference="83" description="Heading error beyond which the off-heading alarm counts, &gt; 0" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.08726646259971647"/>
    <Float64 name="off_heading_delay" valueReference="84" description="Time the heading error must stay beyond off_heading_limit before the alarm" causality="parameter" variability="tunable" initial="exact" unit="s" min="0" start="30"/>
    <Float64 name="law4_lambda1" valueReference="85" description="Law 4: λ1 of its yaw-rate stage, c2 = λ1·T + 1/(4μ1²) (C5)" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" start="0.3"/>
    <Float64 name="law4_mu1" valueReference="86" description="Law 4: L2-gain attenuation level μ1 (C11), &gt; 0" causality="parameter" variability="tunable" initial="exact" min="0" start="2"/>
    <Float64 name="law4_eps1" valueReference="87" description="Law 4: learning rate ε1 of its tuning law (C12)" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" start="3"/>
    <Boolean name="law4_svm_dictionary" valueReference="88" description="Law 4: support vectors, true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s], false = x(k−1), x(k−2) (eq. 48)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="wave_filter_enabled" valueReference="90" description="Wave filter: the law acts on the low-frequency heading and yaw rate estimated from the measured ones (passive observer after Fossen &amp; Strand 1999)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="wave_filter_peak_frequency" valueReference="91" description="Wave filter: peak frequency ω₀ of its wave model (the notch), &gt; wave_filter_bandwidth" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.8"/>
    <Float64 name="wave_filter_damping" valueReference="92" description="Wave filter: relative damping λ of its wave model, &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.1"/>
    <Float64 name="wave_filter_notch_damping" valueReference="93" description="Wave filter: relative damping ζ_n of the notch, &gt; wave_filter_damping" causality="parameter" variability="fixed" initial="exact" min="0" start="0.3"/>
    <Float64 name="wave_filter_bandwidth" valueReference="94" description="Wave filter: bandwidth ω_o of the low-frequency estimate (triple pole of the heading, rate and bias errors), &lt; wave_filter_peak_frequency" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.2"/>
    <Float64 name="wave_filter_rate_gain" valueReference="95" description="Wave filter: gain l_r of the correction of r̂ from the measured yaw rate, ≥ 0" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.1"/>
    <Float64 name="heading_estimate" valueReference="96" description="Wave filter: estimated low-frequency heading ψ̂ the law acts on (the measured heading when the filter is off)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_rate_estimate" valueReference="97" description="Wave filter: estimated low-frequency yaw rate r̂ the law acts on (the measured yaw rate when off)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="wave_heading_estimate" valueReference="98" description="Wave filter: estimated wave-frequency yaw ψ̂_w (0 when off)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="yaw_bias_estimate" valueReference="99" description="Wave filter: estimated bias b̂ of T·r&apos; + b = K·δ (the yaw damping, model error and slow disturbances; 0 when off)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Boolean name="wave_filter_derive_gains" valueReference="100" description="Wave filter: true = bandwidth sqrt(wave_filter_peak_frequency / T) and rate gain 1/T from the nominal T (wave_filter_bandwidth and wave_filter_rate_gain unused), false = those two as set" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="law4_lambda" valueReference="101" description="Law 4: rate λ_h of its heading stage beyond law4_knee (C1); below it, lambda" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" start="0.3"/>
    <Float64 name="law4_knee" valueReference="102" description="Law 4: heading error up to which its heading stage keeps the rate lambda (C1)" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.004363323129985824"/>
    <Float64 name="law4_deceleration_share" valueReference="103" description="Law 4: share of the yaw-rate filter&apos;s acceleration limit a_max its heading stage may ask for to stop a turn (C1), &gt; 0" causality="parameter" variability="tunable" initial="exact" min="0" start="0.5"/>
    <Float64 name="law4_sigma" valueReference="104" description="Law 4: kernel width σ of its SVM in place of sigma (with the dictionary in the normalised units of [r/r_s, ṙ_c/a_s]), &gt; 0" causality="parameter" variability="tunable" initial="exact" min="0" start="0.6"/>
    <Float64 name="law4_wave_eps1" valueReference="105" description="Law 4: learning rate ε1 of its tuning law (C12) with the wave filter on, in place of law4_eps1" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" start="0.05"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies="1 4"/>
    <Output valueReference="16" dependencies="1 2 4 5"/>
    <Output valueReference="17" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="18" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="19" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="60" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="61" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="62" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="63" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="64" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="65" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="80" dependencies="1 2 3 4 5 6"/>
    <Output valueReference="81" dependencies="6"/>
    <Output valueReference="82" dependencies="1 4"/>
    <Output valueReference="96" dependencies="4 5 6"/>
    <Output valueReference="97" dependencies="4 5 6"/>
    <Output valueReference="98" dependencies="4 5 6"/>
    <Output valueReference="99" dependencies="4 5 6"/>
    <InitialUnknown valueReference="10" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="14" dependencies=""/>
    <InitialUnknown valueReference="15" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="16" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="17" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="18" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="19" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="60" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="61" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="62" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="63" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="64" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="65" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="80" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="81" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="82" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="96" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="97" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="98" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
    <InitialUnknown valueReference="99" dependencies="1 2 3 4 5 6 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 40 41 42 43 44 50 70 71 72 73 74 75 76 83 84 85 86 87 88 90 91 92 93 94 95"/>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ScenarioSignals" instantiationToken="{042623d1-9e27-5044-9ce2-eee86ae2c512}" description="Reference and disturbance signals of the article&apos;s experiments A-F (SPEC.md section 4), chosen by the parameter `scenario`, with an optional second-order reference prefilter that also supplies the reference derivatives." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="ScenarioSignals" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="ScenarioSignals" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="rad in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="rad/s2 in deg/s2" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64Type name="V" unit="V"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="m" unit="m"/>
    <EnumerationType name="Scenario">
      <Item name="A" value="1" description="+60 deg step"/>
      <Item name="B" value="2" description="A; set the plant&apos;s m_p = 0.15 kg (added mass)"/>
      <Item name="C" value="3" description="A with held Gaussian noise on e (golden noise_C)"/>
      <Item name="D" value="4" description="A with +1 V at 20 s and -1 V at 40 s for 0.1 s on u_dist"/>
      <Item name="E" value="5" description="A with the payload torque -m_p g l_p sin(theta_ref) from 30 s"/>
      <Item name="F" value="6" description="+60 deg, then +30 deg more at 30 s"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: parameter checks, mode changes, faults"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.002"/>
  <ModelVariables>
    <Float64 name="time" valueReference="18" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Reference pitch angle" causality="output" variability="continuous" declaredType="rad in deg"/>
    <Float64 name="theta_ref_dot" valueReference="1" description="Reference rate (0 without the prefilter)" causality="output" variability="continuous" declaredType="rad/s in deg/s"/>
    <Float64 name="theta_ref_ddot" valueReference="2" description="Reference acceleration (0 without the prefilter)" causality="output" variability="continuous" declaredType="rad/s2 in deg/s2"/>
    <Float64 name="u_dist" valueReference="3" description="Actuator disturbance for the plant&apos;s u_dist (scenario D)" causality="output" variability="continuous" declaredType="V"/>
    <Float64 name="tau_d" valueReference="4" description="Disturbance torque for the plant&apos;s tau_d (scenario E)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="e_noise" valueReference="5" description="Noise for the controller&apos;s e_noise (scenario C)" causality="output" variability="continuous" declaredType="rad in deg"/>
    <Enumeration name="scenario" valueReference="6" description="Which experiment (SPEC.md section 4)" causality="parameter" variability="fixed" initial="exact" declaredType="Scenario" start="1"/>
    <Float64 name="step" valueReference="7" description="First reference step" causality="parameter" variability="fixed" initial="exact" declaredType="rad in deg" start="1.0471975511965976"/>
    <Float64 name="step2" valueReference="8" description="Second step of F" causality="parameter" variability="fixed" initial="exact" declaredType="rad in deg" start="0.5235987755982988"/>
    <Float64 name="t_step2" valueReference="9" description="Time of F&apos;s second step" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="30"/>
    <Float64 name="pulse" valueReference="10" description="Amplitude of D&apos;s pulses" causality="parameter" variability="fixed" initial="exact" declaredType="V" start="1"/>
    <Float64 name="pulse_width" valueReference="11" description="Width of D&apos;s pulses" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.1"/>
    <Float64 name="t_pulse1" valueReference="12" description="Start of D&apos;s +pulse" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="20"/>
    <Float64 name="t_pulse2" valueReference="13" description="Start of D&apos;s -pulse" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="40"/>
    <Float64 name="m_p" valueReference="14" description="Payload mass of E" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0" start="0.15"/>
    <Float64 name="l_p" valueReference="15" description="Payload lever arm of E" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0" start="0.1"/>
    <Float64 name="t_payload" valueReference="16" description="Start of E&apos;s payload torque" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="30"/>
    <Float64 name="prefilter_tau" valueReference="17" description="Reference prefilter time constant (0 = raw steps)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="0" dependencies="6 7 8 9 10 11 12 13 14 15 16 17"/>
    <InitialUnknown valueReference="1" dependencies="6 7 8 9 10 11 12 13 14 15 16 17"/>
    <InitialUnknown valueReference="2" dependencies="6 7 8 9 10 11 12 13 14 15 16 17"/>
    <InitialUnknown valueReference="3" dependencies="6 7 8 9 10 11 12 13 14 15 16 17"/>
    <InitialUnknown valueReference="4" dependencies="6 7 8 9 10 11 12 13 14 15 16 17"/>
    <InitialUnknown valueReference="5" dependencies="6 7 8 9 10 11 12 13 14 15 16 17"/>
  </ModelStructure>
</fmiModelDescription>

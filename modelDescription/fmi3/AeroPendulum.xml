<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AeroPendulum" instantiationToken="{7d01e545-7aa5-5deb-9ee5-64d4c1c944d0}" description="VTOL aero-pendulum pitch plant (DC motor and arm, Eq. 10 of the article) with optional sin gravity, Coulomb friction, stiction, motor dead zone, added mass and disturbance inputs. Exact zero-order hold when linear, RK4 otherwise." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="AeroPendulum" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="AeroPendulum" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="A/s">
      <BaseUnit A="1" s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="V" unit="V"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="rad in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="rad/s2 in deg/s2" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64Type name="A" unit="A"/>
    <Float64Type name="N.m/A" unit="N.m/A"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="N.m.s/rad" unit="N.m.s/rad"/>
    <Float64Type name="N.m/rad" unit="N.m/rad"/>
    <Float64Type name="Ohm" unit="Ohm"/>
    <Float64Type name="H" unit="H"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="A/s" unit="A/s"/>
    <EnumerationType name="GravityModel">
      <Item name="linear" value="1" description="K theta (Eq. 10)"/>
      <Item name="sin" value="2" description="K sin(theta), theta from the hanging vertical"/>
    </EnumerationType>
    <EnumerationType name="Integrator">
      <Item name="auto" value="1" description="exact ZOH when linear, RK4 otherwise"/>
      <Item name="zoh" value="2" description="exact zero-order hold (linear model only)"/>
      <Item name="rk4" value="3" description="classical RK4 with bounded substeps"/>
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
    <Float64 name="time" valueReference="25" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="0" description="Motor voltage command from the controller" causality="input" variability="continuous" declaredType="V" start="0"/>
    <Float64 name="u_dist" valueReference="1" description="Actuator disturbance added to u after the controller&apos;s saturation (scenario D)" causality="input" variability="continuous" declaredType="V" start="0"/>
    <Float64 name="tau_d" valueReference="2" description="Disturbance torque on the arm (scenario E)" causality="input" variability="continuous" declaredType="N.m" start="0"/>
    <Float64 name="theta" valueReference="3" description="Arm pitch angle from the hanging vertical" causality="output" variability="continuous" declaredType="rad in deg"/>
    <Float64 name="thetadot" valueReference="4" description="Arm pitch rate" causality="output" variability="continuous" declaredType="rad/s in deg/s" derivative="3"/>
    <Float64 name="thetaddot" valueReference="5" description="Arm pitch acceleration (depends directly on tau_d)" causality="output" variability="continuous" declaredType="rad/s2 in deg/s2" derivative="4"/>
    <Float64 name="I" valueReference="6" description="Motor current" causality="output" variability="continuous" declaredType="A"/>
    <Float64 name="Kt" valueReference="7" description="Motor torque constant (Table 1: 0.029; calibrated preset: 0.20706)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/A" min="0" start="0.029"/>
    <Float64 name="J" valueReference="8" description="Arm inertia" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0" start="0.058"/>
    <Float64 name="B" valueReference="9" description="Viscous friction coefficient" causality="parameter" variability="fixed" initial="exact" declaredType="N.m.s/rad" min="0" start="0.041"/>
    <Float64 name="K" valueReference="10" description="Restoring (gravity) stiffness" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" min="0" start="0.32"/>
    <Float64 name="Rm" valueReference="11" description="Armature resistance" causality="parameter" variability="fixed" initial="exact" declaredType="Ohm" min="0" start="3"/>
    <Float64 name="Lm" valueReference="12" description="Armature inductance" causality="parameter" variability="fixed" initial="exact" declaredType="H" min="0" start="0.06"/>
    <Float64 name="theta_0" valueReference="13" description="Initial arm angle" causality="parameter" variability="fixed" initial="exact" declaredType="rad in deg" start="0"/>
    <Float64 name="omega_0" valueReference="14" description="Initial arm rate" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s in deg/s" start="0"/>
    <Float64 name="I_0" valueReference="15" description="Initial motor current" causality="parameter" variability="fixed" initial="exact" declaredType="A" start="0"/>
    <Float64 name="m_p" valueReference="16" description="Added point mass (scenario B)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0" start="0"/>
    <Float64 name="l_p" valueReference="17" description="Lever arm of the added mass" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0" start="0.1"/>
    <Enumeration name="gravity" valueReference="18" description="Gravity model: linear K theta or K sin(theta)" causality="parameter" variability="fixed" initial="exact" declaredType="GravityModel" start="1"/>
    <Float64 name="tau_c" valueReference="19" description="Coulomb friction torque (0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" min="0" start="0"/>
    <Float64 name="tau_s" valueReference="20" description="Stiction breakaway torque, Karnopp model (0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" min="0" start="0"/>
    <Float64 name="v_db" valueReference="21" description="Motor dead zone half-width (0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="V" min="0" start="0"/>
    <Enumeration name="integrator" valueReference="22" description="How a step is integrated" causality="parameter" variability="fixed" initial="exact" declaredType="Integrator" start="1"/>
    <Float64 name="rk4_max_substep" valueReference="23" description="Longest RK4 substep (T/10 by default)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.0002"/>
    <Float64 name="der(I)" valueReference="24" description="Rate of change of the motor current (Model Exchange&apos;s third state derivative)" causality="local" variability="continuous" declaredType="A/s" derivative="6"/>
    <Float64 name="z[1]" valueReference="26" description="Model Exchange event indicator: a change of sign is a state event" causality="local" variability="continuous"/>
    <Float64 name="z[2]" valueReference="27" description="Model Exchange event indicator: a change of sign is a state event" causality="local" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies="3"/>
    <Output valueReference="4" dependencies="4"/>
    <Output valueReference="5" dependencies="2 3 4 6"/>
    <Output valueReference="6" dependencies="6"/>
    <ContinuousStateDerivative valueReference="4" dependencies="4"/>
    <ContinuousStateDerivative valueReference="5" dependencies="2 3 4 6"/>
    <ContinuousStateDerivative valueReference="24" dependencies="0 1 6"/>
    <InitialUnknown valueReference="3" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23"/>
    <InitialUnknown valueReference="4" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23"/>
    <InitialUnknown valueReference="5" dependencies="2 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23"/>
    <InitialUnknown valueReference="6" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23"/>
    <InitialUnknown valueReference="24" dependencies="0 1 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23"/>
    <EventIndicator valueReference="26"/>
    <EventIndicator valueReference="27"/>
  </ModelStructure>
</fmiModelDescription>

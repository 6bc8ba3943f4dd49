<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AeroPendulum" guid="{37420813-e209-56ef-b56f-9f89171a98f5}" description="VTOL aero-pendulum pitch plant (DC motor and arm, Eq. 10 of the article) with optional sin gravity, Coulomb friction, stiction, motor dead zone, added mass and disturbance inputs. Exact zero-order hold when linear, RK4 otherwise." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="AeroPendulum" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="AeroPendulum" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <SimpleType name="GravityModel">
      <Enumeration>
        <Item name="linear" value="1" description="K theta (Eq. 10)"/>
        <Item name="sin" value="2" description="K sin(theta), theta from the hanging vertical"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Integrator">
      <Enumeration>
        <Item name="auto" value="1" description="exact ZOH when linear, RK4 otherwise"/>
        <Item name="zoh" value="2" description="exact zero-order hold (linear model only)"/>
        <Item name="rk4" value="3" description="classical RK4 with bounded substeps"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: parameter checks, mode changes, faults"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.002"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="Motor voltage command from the controller" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_dist" valueReference="1" description="Actuator disturbance added to u after the controller&apos;s saturation (scenario D)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_d" valueReference="2" description="Disturbance torque on the arm (scenario E)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="3" description="Arm pitch angle from the hanging vertical" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="thetadot" valueReference="4" description="Arm pitch rate" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" derivative="4"/>
    </ScalarVariable>
    <ScalarVariable name="thetaddot" valueReference="5" description="Arm pitch acceleration (depends directly on tau_d)" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="5"/>
    </ScalarVariable>
    <ScalarVariable name="I" valueReference="6" description="Motor current" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="Kt" valueReference="7" description="Motor torque constant (Table 1: 0.029; calibrated preset: 0.20706)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="0" start="0.029"/>
    </ScalarVariable>
    <ScalarVariable name="J" valueReference="8" description="Arm inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.058"/>
    </ScalarVariable>
    <ScalarVariable name="B" valueReference="9" description="Viscous friction coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0.041"/>
    </ScalarVariable>
    <ScalarVariable name="K" valueReference="10" description="Restoring (gravity) stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="Rm" valueReference="11" description="Armature resistance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="Lm" valueReference="12" description="Armature inductance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="theta_0" valueReference="13" description="Initial arm angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_0" valueReference="14" description="Initial arm rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="I_0" valueReference="15" description="Initial motor current" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="m_p" valueReference="16" description="Added point mass (scenario B)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="l_p" valueReference="17" description="Lever arm of the added mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="18" description="Gravity model: linear K theta or K sin(theta)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GravityModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_c" valueReference="19" description="Coulomb friction torque (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_s" valueReference="20" description="Stiction breakaway torque, Karnopp model (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_db" valueReference="21" description="Motor dead zone half-width (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="22" description="How a step is integrated" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Integrator" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="rk4_max_substep" valueReference="23" description="Longest RK4 substep (T/10 by default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="der(I)" valueReference="24" description="Rate of change of the motor current (Model Exchange&apos;s third state derivative)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="7"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="4"/>
      <Unknown index="5" dependencies="5"/>
      <Unknown index="6" dependencies="3 4 5 7"/>
      <Unknown index="7" dependencies="7"/>
    </Outputs>
    <Derivatives>
      <Unknown index="5" dependencies="5"/>
      <Unknown index="6" dependencies="3 4 5 7"/>
      <Unknown index="25" dependencies="1 2 7"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="5" dependencies="8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="6" dependencies="3 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="7" dependencies="8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="25" dependencies="1 2 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

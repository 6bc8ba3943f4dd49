<?xml version="1.0" encoding="UTF-8"?>
<fmiTerminalsAndIcons fmiVersion="3.0">
  <Terminals>
    <Terminal name="loop" matchingRule="bus" terminalKind="vtol-fmi:aero-pendulum-loop" description="The plant side of the closed loop: voltage, disturbance voltage and torque in; angle, rate and acceleration out (the same on AeroPendulum and RigAdapter)">
      <TerminalMemberVariable variableName="u" memberName="u" variableKind="signal"/>
      <TerminalMemberVariable variableName="u_dist" memberName="u_dist" variableKind="signal"/>
      <TerminalMemberVariable variableName="tau_d" memberName="tau_d" variableKind="signal"/>
      <TerminalMemberVariable variableName="theta" memberName="theta" variableKind="signal"/>
      <TerminalMemberVariable variableName="thetadot" memberName="thetadot" variableKind="signal"/>
      <TerminalMemberVariable variableName="thetaddot" memberName="thetaddot" variableKind="signal"/>
    </Terminal>
  </Terminals>
</fmiTerminalsAndIcons>

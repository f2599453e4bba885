<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RingPack" guid="{f596fd72-a556-996b-87d9-f51958965c7c}" description="Piston ring pack of a diesel engine: axial motion, twist and ring-liner oil film of two compression rings and the oil ring, gas flows between cylinder, lands, grooves and crankcase, blow-by and ring friction (after Hernandez-Comas et al., Lubricants 2021, 9, 25)" author="RingPack developers" version="0.1.0" license="MIT" generationTool="RingPack fmu-build" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RingPack" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="kPa" factor="0.001"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1.0" offset="-273.15"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="um" factor="1000000.0"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="mg" factor="1000000.0"/>
      <DisplayUnit name="g" factor="1000.0"/>
    </Unit>
    <Unit name="kg/s">
      <BaseUnit kg="1" s="-1"/>
      <DisplayUnit name="g/s" factor="1000.0"/>
    </Unit>
    <Unit name="kg/cycle">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g/cycle" factor="1000.0"/>
      <DisplayUnit name="mg/cycle" factor="1000000.0"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1000000.0"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1000000.0"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100.0"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
      <DisplayUnit name="mPa.s" factor="1000.0"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
    <Unit name="1/Pa">
      <BaseUnit kg="-1" m="1" s="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="J/(kg.K)">
      <BaseUnit m="2" s="-2" K="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: clamped values, recoverable conditions"/>
    <Category name="logStatusError" description="Errors: refused inputs, parameters or calls, failed steps"/>
    <Category name="logStatusFatal" description="Fatal errors: caught panics; the instance is unusable"/>
    <Category name="logEvents" description="Events: completed cycles with their blow-by, inlet valve closing"/>
    <Category name="logAll" description="Everything, including every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.33333333333333337" stepSize="4.62962962962963e-5"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="p_cyl" valueReference="0" description="Cylinder pressure above ring 1 (absolute); the top-land crevice is at this pressure" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="101300.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="omega" valueReference="1" description="Crank speed; the crank angle theta is integrated from it" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" start="376.99111843077515" min="0.0" max="2000.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="p_crankcase" valueReference="2" description="Crankcase pressure below ring 3 (absolute)" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="101300.0" min="0.0" max="10000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="T_liner" valueReference="3" description="Liner temperature; oil properties are taken at it" causality="input" variability="continuous">
      <Real unit="K" start="430.0" min="200.0" max="800.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta" valueReference="4" description="Crank angle in [0, 4 pi), 0 = firing TDC" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="piston.y" valueReference="5" description="Piston pin height above the crank centre" causality="output" variability="continuous">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="piston.v" valueReference="6" description="Piston velocity, positive towards the head" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="piston.a" valueReference="7" description="Piston acceleration" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="land2.p" valueReference="8" description="Second-land pressure (between rings 1 and 2; the paper&apos;s location 1)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="land3.p" valueReference="9" description="Third-land pressure (between rings 2 and 3; the paper&apos;s location 2)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="groove1.p" valueReference="10" description="Gas pressure in the groove behind ring 1" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="groove2.p" valueReference="11" description="Gas pressure in the groove behind ring 2" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="groove3.p" valueReference="12" description="Gas pressure in the groove behind ring 3" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="ring1.lift" valueReference="13" description="Ring 1 normalised lift z/c: 0 on the lower groove flank, 1 on the upper" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="ring1.z" valueReference="14" description="Ring 1 axial lift in its groove, clamped to [0, c]" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="ring1.lift_ID" valueReference="15" description="Ring 1 inner-edge lift over c, z + (a/2) psi" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="ring1.lift_OD" valueReference="16" description="Ring 1 outer-edge lift over c, z - (a/2) psi" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="ring1.twist" valueReference="17" description="Ring 1 twist, positive = inner diameter up (quasi-static moment balance)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="ring1.F_friction" valueReference="18" description="Ring-liner friction force on ring 1, up positive (against the piston&apos;s motion)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="ring1.h_film" valueReference="19" description="Minimum oil film thickness between ring 1&apos;s face and the liner" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="ring1.W_asperity" valueReference="20" description="Asperity contact load between ring 1&apos;s face and the liner (Greenwood-Tripp)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="ring1.mdot_gap" valueReference="21" description="Mass flow through ring 1&apos;s end gap, positive downward (a sample at the communication point: for mass balances use ring1.mdot_gap_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="ring1.mdot_flank" valueReference="22" description="Mass flow from groove 1 over ring 1&apos;s lower flank, positive downward (a sample at the communication point: for mass balances use ring1.mdot_flank_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="ring1.mdot_upper_flank" valueReference="23" description="Mass flow over ring 1&apos;s upper flank into groove 1, positive downward (a sample at the communication point: for mass balances use ring1.mdot_upper_flank_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="ring2.lift" valueReference="24" description="Ring 2 normalised lift z/c: 0 on the lower groove flank, 1 on the upper" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="ring2.z" valueReference="25" description="Ring 2 axial lift in its groove, clamped to [0, c]" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="ring2.lift_ID" valueReference="26" description="Ring 2 inner-edge lift over c, z + (a/2) psi" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="ring2.lift_OD" valueReference="27" description="Ring 2 outer-edge lift over c, z - (a/2) psi" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="ring2.twist" valueReference="28" description="Ring 2 twist, positive = inner diameter up (quasi-static moment balance)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="ring2.F_friction" valueReference="29" description="Ring-liner friction force on ring 2, up positive (against the piston&apos;s motion)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="ring2.h_film" valueReference="30" description="Minimum oil film thickness between ring 2&apos;s face and the liner" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="ring2.W_asperity" valueReference="31" description="Asperity contact load between ring 2&apos;s face and the liner (Greenwood-Tripp)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="ring2.mdot_gap" valueReference="32" description="Mass flow through ring 2&apos;s end gap, positive downward (a sample at the communication point: for mass balances use ring2.mdot_gap_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="ring2.mdot_flank" valueReference="33" description="Mass flow from groove 2 over ring 2&apos;s lower flank, positive downward (a sample at the communication point: for mass balances use ring2.mdot_flank_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="ring2.mdot_upper_flank" valueReference="34" description="Mass flow over ring 2&apos;s upper flank into groove 2, positive downward (a sample at the communication point: for mass balances use ring2.mdot_upper_flank_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="ring3.lift" valueReference="35" description="Ring 3 normalised lift z/c: 0 on the lower groove flank, 1 on the upper" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="ring3.z" valueReference="36" description="Ring 3 axial lift in its groove, clamped to [0, c]" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="ring3.lift_ID" valueReference="37" description="Ring 3 inner-edge lift over c, z + (a/2) psi" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="ring3.lift_OD" valueReference="38" description="Ring 3 outer-edge lift over c, z - (a/2) psi" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="ring3.twist" valueReference="39" description="Ring 3 twist, positive = inner diameter up (quasi-static moment balance)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="ring3.F_friction" valueReference="40" description="Ring-liner friction force on ring 3, up positive (against the piston&apos;s motion)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="ring3.h_film" valueReference="41" description="Minimum oil film thickness between ring 3&apos;s face and the liner" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="ring3.W_asperity" valueReference="42" description="Asperity contact load between ring 3&apos;s face and the liner (Greenwood-Tripp)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="ring3.mdot_gap" valueReference="43" description="Mass flow through ring 3&apos;s end gap, positive downward (a sample at the communication point: for mass balances use ring3.mdot_gap_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="ring3.mdot_flank" valueReference="44" description="Mass flow from groove 3 over ring 3&apos;s lower flank, positive downward (a sample at the communication point: for mass balances use ring3.mdot_flank_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="ring3.mdot_upper_flank" valueReference="45" description="Mass flow over ring 3&apos;s upper flank into groove 3, positive downward (a sample at the communication point: for mass balances use ring3.mdot_upper_flank_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="blowby.mdot" valueReference="46" description="Blow-by mass flow into the crankcase (ring 3 end gap, lower flank and, collapsed, face) (a sample at the communication point: for mass balances use blowby.mdot_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="blowby.mass" valueReference="47" description="Blow-by mass since the start" causality="output" variability="continuous">
      <Real unit="kg" displayUnit="mg"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="blowby.per_cycle" valueReference="48" description="Blow-by over the last completed 720-degree cycle (0 until one is complete)" causality="output" variability="continuous">
      <Real unit="kg/cycle" displayUnit="mg/cycle"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="blowby.Vdot" valueReference="49" description="Volumetric blow-by at crankcase conditions (the current p_crankcase and engine.T_crankcase), averaged over the last completed cycle (0 until one is complete, and at a crankcase pressure too low for a finite volume)" causality="output" variability="continuous">
      <Real unit="m3/s" displayUnit="L/min"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="blowby.fraction" valueReference="50" description="Last cycle&apos;s blow-by over the mass trapped at inlet valve closing (0 until both are known)" causality="output" variability="continuous">
      <Real unit="1" displayUnit="%"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="blowback.mdot" valueReference="51" description="Reverse blow-by: gas leaving land 2 upward through ring 1&apos;s end gap and lower flank (a sample at the communication point: for mass balances use blowback.mdot_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="blowback.per_cycle" valueReference="52" description="Reverse blow-by over the last completed cycle" causality="output" variability="continuous">
      <Real unit="kg/cycle" displayUnit="mg/cycle"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="crevice.mdot_return" valueReference="53" description="Groove-1 gas returning to the cylinder over ring 1&apos;s upper flank (a sample at the communication point: for mass balances use crevice.mdot_return_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="crevice.per_cycle" valueReference="54" description="Crevice return over the last completed cycle" causality="output" variability="continuous">
      <Real unit="kg/cycle" displayUnit="mg/cycle"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="cylinder.outflow_mass" valueReference="55" description="Net gas mass that left the cylinder into the ring pack since the start" causality="output" variability="continuous">
      <Real unit="kg" displayUnit="mg"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="pack.stored_mass" valueReference="56" description="Gas mass stored in the grooves and lands" causality="output" variability="continuous">
      <Real unit="kg" displayUnit="mg"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="engine.trapped_mass" valueReference="57" description="Cylinder mass at the last inlet valve closing, from p_cyl there (0 before the first)" causality="output" variability="continuous">
      <Real unit="kg" displayUnit="g"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="friction.F" valueReference="58" description="Ring-pack friction force on the rings, up positive" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="friction.power" valueReference="59" description="Power the piston spends against ring-pack friction, -F v" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="friction.fmep" valueReference="60" description="Ring-pack friction mean effective pressure over the last completed cycle (0 until one is complete)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="oil.eta" valueReference="61" description="Oil viscosity at the liner temperature (Roelands, zero gauge pressure)" causality="output" variability="continuous">
      <Real unit="Pa.s" displayUnit="mPa.s"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="theta_start" valueReference="62" description="Crank angle at the start time, 0 = firing TDC" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="0.0" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="engine.bore" valueReference="63" description="Cylinder bore, also the rings&apos; outer diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.078" min="0.02" max="0.5"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="engine.stroke" valueReference="64" description="Piston stroke (crank radius is half)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.06257" min="0.02" max="0.6"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="engine.rod_length" valueReference="65" description="Connecting rod length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.104" min="0.03" max="1.5"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="engine.pin_offset" valueReference="66" description="Piston pin offset from the cylinder axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="engine.compression_ratio" valueReference="67" description="Geometric compression ratio (for the trapped mass)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="20.0" min="2.0" max="40.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="engine.ivc_angle" valueReference="68" description="Crank angle of inlet valve closing, where the trapped mass is taken" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="10.035643198967396" min="0.0" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="engine.T_ivc" valueReference="69" description="Charge temperature at inlet valve closing" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" start="330.0" min="200.0" max="600.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="engine.T_crankcase" valueReference="70" description="Crankcase gas temperature, for the volumetric blow-by" causality="input" variability="continuous">
      <Real unit="K" start="373.15" min="250.0" max="500.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="piston.T_land" valueReference="71" description="Piston land temperature: land and groove gas is isothermal at it (held over a step; follows the engine&apos;s warm-up)" causality="input" variability="continuous">
      <Real unit="K" start="470.0" min="250.0" max="800.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="land2.volume" valueReference="72" description="Second-land gas volume" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="cm3" start="4e-7" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="land3.volume" valueReference="73" description="Third-land gas volume" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="cm3" start="4e-7" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="groove1.volume" valueReference="74" description="Free gas volume of the groove behind ring 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="cm3" start="2.8e-7" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="ring1.axial_height" valueReference="75" description="Ring 1 axial height" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.002" min="0.0003" max="0.01"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="ring1.radial_width" valueReference="76" description="Ring 1 radial width (= radial flank length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0032" min="0.0003" max="0.01"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="ring1.end_gap" valueReference="77" description="Ring 1 end gap in the running bore" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.00025" min="1e-6" max="0.005"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="ring1.gap_depth" valueReference="78" description="Ring 1 radial depth of the end-gap flow area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0003" min="1e-6" max="0.005"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="ring1.groove_clearance" valueReference="79" description="Ring 1 axial clearance in its groove" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="7e-5" min="5e-6" max="0.001"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="ring1.static_twist" valueReference="80" description="Ring 1 static twist, positive = inner diameter up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="-0.05" max="0.05"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="ring1.mass" valueReference="81" description="Ring 1 mass; 0 = from geometry and contact.ring_density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="ring1.tangential_force" valueReference="82" description="Ring 1 tangential force; &gt; 0 sets the elastic pressure 2 F_t / (D h_ax), 0 = from the free gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="11.7" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="ring1.free_gap" valueReference="83" description="Ring 1 free gap minus closed gap, for the elastic pressure (Eqs. 29-30)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.01" min="0.0" max="0.1"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="ring1.crown_height" valueReference="84" description="Ring 1 barrel face: crown height over the face width" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="5e-6" min="0.0" max="0.0001"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="ring1.flank_oil_layer" valueReference="85" description="Oil layer on ring 1&apos;s flanks; the squeeze film acts below this gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="5e-6" min="1e-8" max="0.01"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="groove2.volume" valueReference="86" description="Free gas volume of the groove behind ring 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="cm3" start="2.3e-7" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="ring2.axial_height" valueReference="87" description="Ring 2 axial height" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.002" min="0.0003" max="0.01"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="ring2.radial_width" valueReference="88" description="Ring 2 radial width (= radial flank length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0032" min="0.0003" max="0.01"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="ring2.end_gap" valueReference="89" description="Ring 2 end gap in the running bore" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0004" min="1e-6" max="0.005"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="ring2.gap_depth" valueReference="90" description="Ring 2 radial depth of the end-gap flow area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0003" min="1e-6" max="0.005"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="ring2.groove_clearance" valueReference="91" description="Ring 2 axial clearance in its groove" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="6e-5" min="5e-6" max="0.001"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="ring2.static_twist" valueReference="92" description="Ring 2 static twist, positive = inner diameter up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="-0.05" max="0.05"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="ring2.mass" valueReference="93" description="Ring 2 mass; 0 = from geometry and contact.ring_density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="ring2.tangential_force" valueReference="94" description="Ring 2 tangential force; &gt; 0 sets the elastic pressure 2 F_t / (D h_ax), 0 = from the free gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="9.4" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="ring2.free_gap" valueReference="95" description="Ring 2 free gap minus closed gap, for the elastic pressure (Eqs. 29-30)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.01" min="0.0" max="0.1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="ring2.taper_angle" valueReference="96" description="Ring 2 taper face angle, gap growing towards the upper edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.017453292519943295" min="0.0" max="0.05"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="ring2.flank_oil_layer" valueReference="97" description="Oil layer on ring 2&apos;s flanks; the squeeze film acts below this gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="5e-6" min="1e-8" max="0.01"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="groove3.volume" valueReference="98" description="Free gas volume of the groove behind ring 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="cm3" start="2.5e-7" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="ring3.axial_height" valueReference="99" description="Ring 3 axial height" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.003" min="0.0003" max="0.01"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="ring3.radial_width" valueReference="100" description="Ring 3 radial width (= radial flank length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0025" min="0.0003" max="0.01"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="ring3.end_gap" valueReference="101" description="Ring 3 end gap in the running bore" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.00035" min="1e-6" max="0.005"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="ring3.gap_depth" valueReference="102" description="Ring 3 radial depth of the end-gap flow area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0025" min="1e-6" max="0.005"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="ring3.groove_clearance" valueReference="103" description="Ring 3 axial clearance in its groove" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="4e-5" min="5e-6" max="0.001"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="ring3.static_twist" valueReference="104" description="Ring 3 static twist, positive = inner diameter up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="-0.05" max="0.05"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="ring3.mass" valueReference="105" description="Ring 3 mass; 0 = from geometry and contact.ring_density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="ring3.tangential_force" valueReference="106" description="Ring 3 tangential force; &gt; 0 sets the elastic pressure 2 F_t / (D h_ax), 0 = from the free gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="20.0" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="ring3.free_gap" valueReference="107" description="Ring 3 free gap minus closed gap, for the elastic pressure (Eqs. 29-30)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.01" min="0.0" max="0.1"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="ring3.rail_width" valueReference="108" description="Ring 3 width of each of its two rails" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0003" min="1e-5" max="0.005"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="ring3.flank_oil_layer" valueReference="109" description="Oil layer on ring 3&apos;s flanks; the squeeze film acts below this gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="5e-6" min="1e-8" max="0.01"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="gas.R" valueReference="110" description="Specific gas constant of the blow-by gas" causality="parameter" variability="fixed" initial="exact">
      <Real unit="J/(kg.K)" start="287.0" min="50.0" max="5000.0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="gas.gamma" valueReference="111" description="Ratio of specific heats" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1.33" min="1.01" max="1.7"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="gas.mu0" valueReference="112" description="Sutherland reference viscosity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" start="1.716e-5" min="1e-6" max="0.0001"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="gas.T0" valueReference="113" description="Sutherland reference temperature" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" start="273.15" min="100.0" max="500.0"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="gas.S" valueReference="114" description="Sutherland constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" start="110.4" min="1.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="gas.flank_leak_gap" valueReference="115" description="Smallest flank gap for leakage (composite flank roughness)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="1e-6" min="1e-9" max="1e-5"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="oil.eta0" valueReference="116" description="Oil viscosity at oil.T0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" displayUnit="mPa.s" start="0.092" min="0.0001" max="10.0"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="oil.T0" valueReference="117" description="Reference temperature of the oil properties" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" start="313.15" min="250.0" max="450.0"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="oil.beta0" valueReference="118" description="Roelands temperature-viscosity coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/K" start="0.04664" min="0.0001" max="1.0"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="oil.alpha0" valueReference="119" description="Pressure-viscosity coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/Pa" start="1.5e-8" min="0.0" max="1e-7"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="contact.sigma" valueReference="122" description="Composite RMS roughness of the Greenwood-Tripp contact" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="5e-7" min="1e-9" max="1e-5"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="contact.sigma_beta_xi" valueReference="123" description="Roughness parameter sigma beta xi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.04" min="0.0001" max="1.0"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="contact.sigma_over_beta" valueReference="124" description="Asperity slope parameter sigma/beta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.001" min="1e-6" max="1.0"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="contact.E_ring" valueReference="125" description="Young&apos;s modulus of the rings" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="110000000000.0" min="1000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="contact.E_liner" valueReference="126" description="Young&apos;s modulus of the liner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="110000000000.0" min="1000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="contact.nu_ring" valueReference="127" description="Poisson ratio of the rings" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.3" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="contact.nu_liner" valueReference="128" description="Poisson ratio of the liner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.3" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="contact.rho_ring" valueReference="129" description="Ring material density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="7300.0" min="1000.0" max="25000.0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="contact.penalty_factor" valueReference="130" description="Flank hard-stop stiffness below zero gap, in Greenwood-Tripp slopes at contact" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="10.0" min="1.0" max="10000.0"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="contact.tau0" valueReference="131" description="Limiting shear stress of the boundary film (Eq. 20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="2000000.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="contact.zeta" valueReference="132" description="Asperity friction coefficient (Eq. 20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.17" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="solver.order" valueReference="133" description="Integration method by its order: 2 = two-stage Rosenbrock (ROS2S, the default), 3 = ROS34PW2 (for tight tolerances)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="2.0" min="2.0" max="3.0"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="solver.relative_tolerance" valueReference="134" description="Relative tolerance of the integrator&apos;s local error" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.001" min="1e-10" max="0.1"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="solver.absolute_tolerance_factor" valueReference="135" description="Absolute tolerance as a fraction of each state&apos;s typical size" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.001" min="1e-12" max="0.1"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="solver.max_step" valueReference="136" description="Largest internal step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001" min="1e-9" max="1.0"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="solver.jacobian_reuse_error" valueReference="137" description="Keep the Jacobian for the next step only while the error norm is below this and the regime (contacts, directions) is unchanged (0 = a fresh one every step)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.02" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="cylinder.mdot_out_mean" valueReference="138" description="Net mass flow out of the cylinder into the ring pack (ring 1&apos;s end gap and upper flank), mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step): its sum times the steps is the change of cylinder.outflow_mass" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="cylinder.H_out_mean" valueReference="139" description="Enthalpy flow leaving the cylinder with that gas, c_p T times the net mass flow, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step); the model takes the leakage gas at the piston land temperature piston.T_land (c_p = gas.gamma gas.R / (gas.gamma - 1)), not at the cylinder gas temperature" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="cylinder.outflow_enthalpy" valueReference="140" description="Enthalpy carried out of the cylinder by the net outflow since the start, c_p piston.T_land per kg" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="blowby.mdot_mean" valueReference="141" description="Blow-by mass flow into the crankcase, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="blowback.mdot_mean" valueReference="142" description="Reverse blow-by out of land 2 upward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="crevice.mdot_return_mean" valueReference="143" description="Groove-1 gas returning to the cylinder over ring 1&apos;s upper flank, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="ring1.mdot_gap_mean" valueReference="144" description="Mass flow through ring 1&apos;s end gap, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="ring1.mdot_flank_mean" valueReference="145" description="Mass flow from groove 1 over ring 1&apos;s lower flank, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="ring1.mdot_upper_flank_mean" valueReference="146" description="Mass flow over ring 1&apos;s upper flank into groove 1, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="ring2.mdot_gap_mean" valueReference="147" description="Mass flow through ring 2&apos;s end gap, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="ring2.mdot_flank_mean" valueReference="148" description="Mass flow from groove 2 over ring 2&apos;s lower flank, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="ring2.mdot_upper_flank_mean" valueReference="149" description="Mass flow over ring 2&apos;s upper flank into groove 2, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="ring3.mdot_gap_mean" valueReference="150" description="Mass flow through ring 3&apos;s end gap, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="ring3.mdot_flank_mean" valueReference="151" description="Mass flow from groove 3 over ring 3&apos;s lower flank, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="ring3.mdot_upper_flank_mean" valueReference="152" description="Mass flow over ring 3&apos;s upper flank into groove 3, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="ring1.flutter" valueReference="153" description="Ring 1&apos;s groove traverses in the last completed 720-degree cycle (0 until one is complete): with hysteresis on its lift z over the groove clearance c, the ring is down once z &lt; c/4 and up once z &gt; 3c/4, and each change between down and up is one traverse, watched at every accepted solver step, not only at communication points. A whole number: 2 for a ring that lifts once and comes back, 0 for a sealed ring, many for one that flutters" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="ring2.flutter" valueReference="154" description="Ring 2&apos;s groove traverses in the last completed 720-degree cycle (0 until one is complete): with hysteresis on its lift z over the groove clearance c, the ring is down once z &lt; c/4 and up once z &gt; 3c/4, and each change between down and up is one traverse, watched at every accepted solver step, not only at communication points. A whole number: 2 for a ring that lifts once and comes back, 0 for a sealed ring, many for one that flutters" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="ring3.flutter" valueReference="155" description="Ring 3&apos;s groove traverses in the last completed 720-degree cycle (0 until one is complete): with hysteresis on its lift z over the groove clearance c, the ring is down once z &lt; c/4 and up once z &gt; 3c/4, and each change between down and up is one traverse, watched at every accepted solver step, not only at communication points. A whole number: 2 for a ring that lifts once and comes back, 0 for a sealed ring, many for one that flutters" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="ring1.land_clearance" valueReference="156" description="Ring 1 radial clearance between the piston land and the liner: the ring&apos;s overhang, whose flanks see the land pressures" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0003" min="0.0" max="0.005"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="ring2.land_clearance" valueReference="157" description="Ring 2 radial clearance between the piston land and the liner: the ring&apos;s overhang, whose flanks see the land pressures" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0003" min="0.0" max="0.005"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="ring3.land_clearance" valueReference="158" description="Ring 3 radial clearance between the piston land and the liner: the ring&apos;s overhang, whose flanks see the land pressures" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0003" min="0.0" max="0.005"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="ring1.collapse" valueReference="159" description="1 while ring 1 collapses radially, else 0: the gas load on its running face outweighs the elastic load and the groove-back pressure that press it on the liner, the film is pulled apart and the face gap opens to the gas (ring1.mdot_face)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="ring2.collapse" valueReference="160" description="1 while ring 2 collapses radially, else 0: the gas load on its running face outweighs the elastic load and the groove-back pressure that press it on the liner, the film is pulled apart and the face gap opens to the gas (ring2.mdot_face)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="ring3.collapse" valueReference="161" description="1 while ring 3 collapses radially, else 0: the gas load on its running face outweighs the elastic load and the groove-back pressure that press it on the liner, the film is pulled apart and the face gap opens to the gas (ring3.mdot_face)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="ring1.mdot_face" valueReference="162" description="Gas mass flow across ring 1&apos;s running face while it collapses, positive downward: laminar channel flow through the face gap, 0 while the ring is held on the liner (a sample at the communication point: for mass balances use ring1.mdot_face_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="ring2.mdot_face" valueReference="163" description="Gas mass flow across ring 2&apos;s running face while it collapses, positive downward: laminar channel flow through the face gap, 0 while the ring is held on the liner (a sample at the communication point: for mass balances use ring2.mdot_face_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="ring3.mdot_face" valueReference="164" description="Gas mass flow across ring 3&apos;s running face while it collapses, positive downward: laminar channel flow through the face gap, 0 while the ring is held on the liner (a sample at the communication point: for mass balances use ring3.mdot_face_mean)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="ring1.mdot_face_mean" valueReference="165" description="Gas mass flow across ring 1&apos;s running face while it collapses, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="ring2.mdot_face_mean" valueReference="166" description="Gas mass flow across ring 2&apos;s running face while it collapses, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="ring3.mdot_face_mean" valueReference="167" description="Gas mass flow across ring 3&apos;s running face while it collapses, positive downward, mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="g/s"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="ring1.lambda_min" valueReference="168" description="Ring 1&apos;s thinnest running-face film in the last completed 720-degree cycle over the composite roughness contact.sigma (0 until one is complete), watched at every accepted solver step: below 0.5 the film is thinner than the Greenwood-Tripp contact model is valid for" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="ring2.lambda_min" valueReference="169" description="Ring 2&apos;s thinnest running-face film in the last completed 720-degree cycle over the composite roughness contact.sigma (0 until one is complete), watched at every accepted solver step: below 0.5 the film is thinner than the Greenwood-Tripp contact model is valid for" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="ring3.lambda_min" valueReference="170" description="Ring 3&apos;s thinnest running-face film in the last completed 720-degree cycle over the composite roughness contact.sigma (0 until one is complete), watched at every accepted solver step: below 0.5 the film is thinner than the Greenwood-Tripp contact model is valid for" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="oil.starved_inlet" valueReference="171" description="1 = each ring&apos;s inlet is fed by the oil film the rings leave on the liner (starved, the default); 0 = every inlet fully flooded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="oil.supply_film" valueReference="172" description="Oil film on the liner below the pack (skirt and splash): the oil ring&apos;s inlet on its down-stroke, and the whole liner&apos;s film at the start" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="1e-5" min="1e-8" max="0.001"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="land2.height" valueReference="173" description="Axial height of the second land, groove 1 to groove 2: sets where ring 2 meets the oil ring 1 left on the liner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.004" min="0.0001" max="0.05"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="land3.height" valueReference="174" description="Axial height of the third land, groove 2 to groove 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0035" min="0.0001" max="0.05"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="ring1.h_inlet" valueReference="175" description="Oil film on the liner at ring 1&apos;s inlet, its leading edge: what the ring before it left there (the supply oil.supply_film for the oil ring on its down-stroke); 0 while the inlets are flooded (oil.starved_inlet = 0)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="ring2.h_inlet" valueReference="176" description="Oil film on the liner at ring 2&apos;s inlet, its leading edge: what the ring before it left there (the supply oil.supply_film for the oil ring on its down-stroke); 0 while the inlets are flooded (oil.starved_inlet = 0)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="ring3.h_inlet" valueReference="177" description="Oil film on the liner at ring 3&apos;s inlet, its leading edge: what the ring before it left there (the supply oil.supply_film for the oil ring on its down-stroke); 0 while the inlets are flooded (oil.starved_inlet = 0)" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="ring1.starvation" valueReference="178" description="How starved ring 1&apos;s inlet is: 0 flooded, 1 dry (the liner&apos;s film cannot fill the minimum gap), the share of the flooded face&apos;s sliding pressure that the starved one does not build at this film and fill ratio" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="ring2.starvation" valueReference="179" description="How starved ring 2&apos;s inlet is: 0 flooded, 1 dry (the liner&apos;s film cannot fill the minimum gap), the share of the flooded face&apos;s sliding pressure that the starved one does not build at this film and fill ratio" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="ring3.starvation" valueReference="180" description="How starved ring 3&apos;s inlet is: 0 flooded, 1 dry (the liner&apos;s film cannot fill the minimum gap), the share of the flooded face&apos;s sliding pressure that the starved one does not build at this film and fill ratio" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="contact.lambda_bound" valueReference="181" description="Film over composite roughness that the running-face film does not go below (Greenwood-Tripp&apos;s validity, 0.5): from 1.1 times it the asperity load rises steeply, and it diverges at it, instead of the model being extrapolated; 0 = Greenwood-Tripp continued to zero gap" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.5" min="0.0" max="4.0"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="oil.approach_squeeze_share" valueReference="182" description="Share of full-film squeeze resistance blended into an approaching running-face film, times the approach&apos;s share of the motion: a regularisation of the cavitated diverging wedge (a taper on its down-stroke), 0.3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.3" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="oil.flank_layer_seals" valueReference="183" description="1 = each flank&apos;s oil layer takes its part of the flank gap and gas passes only what is left (at least gas.flank_leak_gap); 0 = gas passes the whole gap (the default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="bore.distortion0.amplitude" valueReference="184" description="Radial amplitude A_0 of the bore&apos;s order-0 distortion: a uniformly larger bore, which opens each ring&apos;s end gap by 2 pi A_0 (negative: smaller); 0 = round (the default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="0.0" min="-0.001" max="0.001"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="bore.distortion2.amplitude" valueReference="185" description="Radial amplitude A_2 of the bore&apos;s order-2 distortion: the bore&apos;s radius is larger by A_2 cos(2 (phi - phi_2)) around the circumference, uniform along the stroke; light-tight gaps open where a ring cannot follow it; 0 = round (the default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="0.0" min="-0.001" max="0.001"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="bore.distortion2.phase" valueReference="186" description="Phase phi_2 of the bore&apos;s order-2 distortion, the angle of its first maximum: the rings are closed in the model, so only its difference from the other orders&apos; phases matters" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="bore.distortion3.amplitude" valueReference="187" description="Radial amplitude A_3 of the bore&apos;s order-3 distortion: the bore&apos;s radius is larger by A_3 cos(3 (phi - phi_3)) around the circumference, uniform along the stroke; light-tight gaps open where a ring cannot follow it; 0 = round (the default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="0.0" min="-0.001" max="0.001"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable name="bore.distortion3.phase" valueReference="188" description="Phase phi_3 of the bore&apos;s order-3 distortion, the angle of its first maximum: the rings are closed in the model, so only its difference from the other orders&apos; phases matters" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable name="bore.distortion4.amplitude" valueReference="189" description="Radial amplitude A_4 of the bore&apos;s order-4 distortion: the bore&apos;s radius is larger by A_4 cos(4 (phi - phi_4)) around the circumference, uniform along the stroke; light-tight gaps open where a ring cannot follow it; 0 = round (the default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="0.0" min="-0.001" max="0.001"/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable name="bore.distortion4.phase" valueReference="190" description="Phase phi_4 of the bore&apos;s order-4 distortion, the angle of its first maximum: the rings are closed in the model, so only its difference from the other orders&apos; phases matters" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable name="ring1.conformity_gap" valueReference="191" description="The largest light-tight gap between ring 1&apos;s face and a distorted bore (bore.distortion*) around the circumference: 0 while the ring&apos;s load (its elastic load and the gas behind it less the gas on its face) holds it against the bore all round, and always 0 in a round bore" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable name="ring2.conformity_gap" valueReference="192" description="The largest light-tight gap between ring 2&apos;s face and a distorted bore (bore.distortion*) around the circumference: 0 while the ring&apos;s load (its elastic load and the gas behind it less the gas on its face) holds it against the bore all round, and always 0 in a round bore" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable name="ring3.conformity_gap" valueReference="193" description="The largest light-tight gap between ring 3&apos;s face and a distorted bore (bore.distortion*) around the circumference: 0 while the ring&apos;s load (its elastic load and the gas behind it less the gas on its face) holds it against the bore all round, and always 0 in a round bore" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable name="ring1.A_distortion" valueReference="194" description="Area of the light-tight gaps ring 1 leaves in a distorted bore (the integral of the gap over the circumference): gas leaks through them across the face, a laminar channel flow capped by the orifice of this area, beside the end gap (counted in ring1.mdot_gap)" causality="output" variability="continuous">
      <Real unit="m2" displayUnit="mm2"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable name="ring2.A_distortion" valueReference="195" description="Area of the light-tight gaps ring 2 leaves in a distorted bore (the integral of the gap over the circumference): gas leaks through them across the face, a laminar channel flow capped by the orifice of this area, beside the end gap (counted in ring2.mdot_gap)" causality="output" variability="continuous">
      <Real unit="m2" displayUnit="mm2"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable name="ring3.A_distortion" valueReference="196" description="Area of the light-tight gaps ring 3 leaves in a distorted bore (the integral of the gap over the circumference): gas leaks through them across the face, a laminar channel flow capped by the orifice of this area, beside the end gap (counted in ring3.mdot_gap)" causality="output" variability="continuous">
      <Real unit="m2" displayUnit="mm2"/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable name="piston.secondary_motion" valueReference="197" description="1 = the piston&apos;s lateral motion and tilt are integrated beside the rings (outputs piston.* and skirt.*; the rings do not feel them yet); 0 = not (the default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable name="piston.mass" valueReference="198" description="Piston mass without its pin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0.35" min="0.001" max="100.0"/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable name="piston.pin_mass" valueReference="199" description="Piston pin mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0.08" min="0.0" max="50.0"/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable name="piston.inertia" valueReference="200" description="Piston&apos;s moment of inertia about its centre of gravity, for tilting about the pin&apos;s axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.00024" min="1e-8" max="10.0"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable name="piston.skirt_length" valueReference="201" description="Skirt length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.04" min="0.001" max="0.5"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable name="piston.pin_height" valueReference="202" description="Pin axis height above the skirt&apos;s lower edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.026" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable name="piston.gravity_height" valueReference="203" description="Height of the piston&apos;s centre of gravity above the skirt&apos;s lower edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.03" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable name="piston.gravity_offset" valueReference="204" description="Lateral offset of the piston&apos;s centre of gravity from the cylinder axis, in the sense of engine.pin_offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable name="skirt.clearance" valueReference="205" description="Radial clearance between skirt and liner, hot, at the skirt&apos;s mid-height (its widest)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="2.5e-5" min="1e-6" max="0.001"/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable name="skirt.half_arc" valueReference="206" description="Half the angle each of the skirt&apos;s two arcs spans about the thrust and anti-thrust sides" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.6981317007977318" min="0.05" max="1.5"/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable name="skirt.sigma" valueReference="207" description="Composite roughness of skirt and liner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="1e-6" min="1e-8" max="0.0001"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable name="skirt.E" valueReference="208" description="Young&apos;s modulus of the skirt (the liner&apos;s is contact.E_liner)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="70000000000.0" min="1000000000.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable name="piston.x" valueReference="209" description="The piston&apos;s lateral displacement at its pin, positive towards the major thrust side (where the rod pushes it while combustion pushes it down); 0 while piston.secondary_motion is off" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable name="piston.tilt" valueReference="210" description="The piston&apos;s tilt, positive with its top towards the major thrust side; 0 while piston.secondary_motion is off" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable name="piston.e_top" valueReference="211" description="Lateral displacement of the skirt&apos;s top (the paper&apos;s e_t), positive towards the major thrust side; 0 while piston.secondary_motion is off" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable name="piston.e_bottom" valueReference="212" description="Lateral displacement of the skirt&apos;s bottom (the paper&apos;s e_b), positive towards the major thrust side; 0 while piston.secondary_motion is off" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable name="skirt.h_min" valueReference="213" description="The thinnest oil film between skirt and liner (negative: asperities pressed in); 0 while piston.secondary_motion is off" causality="output" variability="continuous">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable name="skirt.F_friction" valueReference="214" description="The skirt&apos;s friction force on the piston, up positive (film shear and asperity friction); 0 while piston.secondary_motion is off" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable name="skirt.barrel" valueReference="215" description="The skirt profile&apos;s barrel: how much further from the liner the skirt&apos;s edges are than its mid-height (parabolic)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="1.5e-5" min="0.0" max="0.0002"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable name="solver.held_input_extrapolation" valueReference="216" description="1 = a cylinder or crankcase pressure given without its derivative is continued over the step along the line through its last two communication points&apos; values (over steps of up to 3 crank degrees and twice the previous step; the default); 0 = held over the step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1.0" min="0.0" max="1.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="" dependenciesKind=""/>
      <Unknown index="6" dependencies="" dependenciesKind=""/>
      <Unknown index="7" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="13" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="14" dependencies="" dependenciesKind=""/>
      <Unknown index="15" dependencies="" dependenciesKind=""/>
      <Unknown index="16" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="" dependenciesKind=""/>
      <Unknown index="21" dependencies="" dependenciesKind=""/>
      <Unknown index="22" dependencies="1 72" dependenciesKind="dependent dependent"/>
      <Unknown index="23" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="" dependenciesKind=""/>
      <Unknown index="26" dependencies="" dependenciesKind=""/>
      <Unknown index="27" dependencies="2 4 72" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="28" dependencies="2 4 72" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="29" dependencies="2 4 72" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="30" dependencies="2 4 72" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="32" dependencies="" dependenciesKind=""/>
      <Unknown index="33" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="34" dependencies="2 4 72" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="35" dependencies="2 4 72" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="36" dependencies="" dependenciesKind=""/>
      <Unknown index="37" dependencies="" dependenciesKind=""/>
      <Unknown index="38" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="41" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
      <Unknown index="43" dependencies="" dependenciesKind=""/>
      <Unknown index="44" dependencies="3 72" dependenciesKind="dependent dependent"/>
      <Unknown index="45" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="2 3 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="48" dependencies="" dependenciesKind=""/>
      <Unknown index="49" dependencies="" dependenciesKind=""/>
      <Unknown index="50" dependencies="3 71" dependenciesKind="dependent dependent"/>
      <Unknown index="51" dependencies="" dependenciesKind=""/>
      <Unknown index="52" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="" dependenciesKind=""/>
      <Unknown index="54" dependencies="1 2 4 72" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="1 2 3 4 72" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="1 2 3 4 72" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="" dependenciesKind=""/>
      <Unknown index="62" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="137" dependencies="" dependenciesKind=""/>
      <Unknown index="138" dependencies="" dependenciesKind=""/>
      <Unknown index="139" dependencies="" dependenciesKind=""/>
      <Unknown index="140" dependencies="" dependenciesKind=""/>
      <Unknown index="141" dependencies="" dependenciesKind=""/>
      <Unknown index="142" dependencies="" dependenciesKind=""/>
      <Unknown index="143" dependencies="" dependenciesKind=""/>
      <Unknown index="144" dependencies="" dependenciesKind=""/>
      <Unknown index="145" dependencies="" dependenciesKind=""/>
      <Unknown index="146" dependencies="" dependenciesKind=""/>
      <Unknown index="147" dependencies="" dependenciesKind=""/>
      <Unknown index="148" dependencies="" dependenciesKind=""/>
      <Unknown index="149" dependencies="" dependenciesKind=""/>
      <Unknown index="150" dependencies="" dependenciesKind=""/>
      <Unknown index="151" dependencies="" dependenciesKind=""/>
      <Unknown index="152" dependencies="" dependenciesKind=""/>
      <Unknown index="153" dependencies="" dependenciesKind=""/>
      <Unknown index="154" dependencies="" dependenciesKind=""/>
      <Unknown index="158" dependencies="1 72" dependenciesKind="dependent dependent"/>
      <Unknown index="159" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="160" dependencies="3 72" dependenciesKind="dependent dependent"/>
      <Unknown index="161" dependencies="1 72" dependenciesKind="dependent dependent"/>
      <Unknown index="162" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="163" dependencies="3 72" dependenciesKind="dependent dependent"/>
      <Unknown index="164" dependencies="" dependenciesKind=""/>
      <Unknown index="165" dependencies="" dependenciesKind=""/>
      <Unknown index="166" dependencies="" dependenciesKind=""/>
      <Unknown index="167" dependencies="" dependenciesKind=""/>
      <Unknown index="168" dependencies="" dependenciesKind=""/>
      <Unknown index="169" dependencies="" dependenciesKind=""/>
      <Unknown index="174" dependencies="" dependenciesKind=""/>
      <Unknown index="175" dependencies="" dependenciesKind=""/>
      <Unknown index="176" dependencies="" dependenciesKind=""/>
      <Unknown index="177" dependencies="" dependenciesKind=""/>
      <Unknown index="178" dependencies="" dependenciesKind=""/>
      <Unknown index="179" dependencies="" dependenciesKind=""/>
      <Unknown index="190" dependencies="1 72" dependenciesKind="dependent dependent"/>
      <Unknown index="191" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="192" dependencies="3 72" dependenciesKind="dependent dependent"/>
      <Unknown index="193" dependencies="1 72" dependenciesKind="dependent dependent"/>
      <Unknown index="194" dependencies="72" dependenciesKind="dependent"/>
      <Unknown index="195" dependencies="3 72" dependenciesKind="dependent dependent"/>
      <Unknown index="208" dependencies="" dependenciesKind=""/>
      <Unknown index="209" dependencies="" dependenciesKind=""/>
      <Unknown index="210" dependencies="" dependenciesKind=""/>
      <Unknown index="211" dependencies="" dependenciesKind=""/>
      <Unknown index="212" dependencies="" dependenciesKind=""/>
      <Unknown index="213" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="192"/>
      <Unknown index="193"/>
      <Unknown index="194"/>
      <Unknown index="195"/>
      <Unknown index="208"/>
      <Unknown index="209"/>
      <Unknown index="210"/>
      <Unknown index="211"/>
      <Unknown index="212"/>
      <Unknown index="213"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

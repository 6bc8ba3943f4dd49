//! The AeroPendulumLoop FMU for FMI 3.0: the same model as the FMI 2.0 binary, exported through the FMI 3.0 front end.

vtol_fmi::export_fmi3!(vtol_fmi::closed_loop::AeroPendulumLoop);

//! The AeroPendulumLoop FMU: signals, controller and plant in one closed loop, exported through the shared FMI 2.0 layer.

vtol_fmi::export_fmu_me!(vtol_fmi::closed_loop::AeroPendulumLoop);

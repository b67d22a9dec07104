//! Control and simulation (lecture chapter 5): joint controllers (PID with anti-windup and torque limits,
//! PD with gravity compensation, computed torque, a position–velocity cascade), sampled at their own period
//! with a zero-order hold, and the integration of the forward dynamics (RK4, semi-implicit Euler).

pub mod controllers;
pub mod simulate;
pub mod tf;

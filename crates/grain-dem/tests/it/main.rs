//! Integration tests of grain-dem: contacts and bonds, conservation, checkpoints and outputs,
//! bad input, the network stability limit, the same bits on any number of threads, and the
//! pore-fluid network.

mod bad_input;
mod bonds_and_conservation;
mod checkpoint_and_output;
mod determinism;
mod external_forces;
mod fluid_coupling;
mod fluid_flow;
mod stability;

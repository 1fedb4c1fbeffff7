//! The paper's reduced ODE model (§II-F, Eq. 10–13): the MATLAB model, as a hybrid system.

mod dopri;
mod model;

pub use self::model::{simulate, ReducedError, ReducedSettings};

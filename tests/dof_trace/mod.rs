//! Shared by the transient tests: a sink that keeps one DOF's history.

use gallop::transient::Sink;

/// The displacement (m) of DOF `dof` at every output sample.
pub struct Trace {
    pub dof: usize,
    pub values: Vec<f64>,
}

impl Trace {
    pub fn new(dof: usize) -> Self {
        Self {
            dof,
            values: Vec::new(),
        }
    }
}

impl Sink for Trace {
    fn sample(
        &mut self,
        _: f64,
        q: &[f64],
        _: &[f64],
        _: &[f64],
    ) -> Result<(), gallop::error::Error> {
        self.values.push(q[self.dof]);
        Ok(())
    }
}

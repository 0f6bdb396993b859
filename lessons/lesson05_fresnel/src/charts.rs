//! `--chart`: placeholder.
use anyhow::Result;
use common::lesson::RunContext;

use crate::Switches;

pub struct Cost;
pub fn charts() {}
pub fn measure_costs() {}
pub fn render_costs() {}
pub fn run_charts(_switches: &Switches, _context: &RunContext<'_>) -> Result<()> {
    anyhow::bail!("not yet")
}

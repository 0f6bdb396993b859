//! `--table`: the reflectance of one interface against the angle of incidence, as CSV.
//!
//! One row per `--step` degrees from 0 to 90: `angle_deg,rs,rp,r_exact,r_schlick`, for light
//! entering a medium of index `--ior` from vacuum, or leaving it into vacuum with
//! `--from-inside` (then every angle past the critical one reads 1: total internal
//! reflection). `r_schlick` is Schlick's approximation done right
//! ([`common::optics::schlick`]).

use std::io::Write;

use anyhow::{Context, Result};
use common::optics::{fresnel, schlick};

use crate::Switches;

use super::Lab;

/// The index `--table` uses when `--ior` is not given: crown glass.
pub const TABLE_IOR: f32 = 1.52;

/// One row of the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableRow {
    pub angle_deg: f64,
    pub rs: f32,
    pub rp: f32,
    pub r_exact: f32,
    pub r_schlick: f32,
}

/// The header line of `--table`.
pub const HEADER: &str = "angle_deg,rs,rp,r_exact,r_schlick";

/// The most rows `--table` prints: 90 001, every thousandth of a degree. A finer `--step`
/// is refused, so that a step of 1e-300 degrees is an error, not a table without end.
pub const MAX_TABLE_ROWS: usize = 90_001;

/// The finest `--step`: the one that prints [`MAX_TABLE_ROWS`] rows.
pub const FINEST_STEP: f64 = 0.001;

/// The rows for light entering index `ior` from vacuum (or, `from_inside`, leaving it), every
/// `step` degrees from 0 up to 90 (90 itself when the steps land on it), one at a time: a
/// table is never held whole.
pub fn table(ior: f32, from_inside: bool, step: f64) -> impl Iterator<Item = TableRow> {
    let (n1, n2) = if from_inside { (ior, 1.0) } else { (1.0, ior) };
    // Multiples of the step, not a running sum, so 0.1 steps do not drift past 90.
    let count = (90.0 / step + 1e-9).floor() as usize;
    (0..=count.min(MAX_TABLE_ROWS - 1)).map(move |i| {
        let angle_deg = i as f64 * step;
        let cos_i = angle_deg.to_radians().cos() as f32;
        let f = fresnel(cos_i, n1, n2);
        TableRow {
            angle_deg,
            rs: f.rs,
            rp: f.rp,
            r_exact: f.reflectance(),
            r_schlick: schlick(cos_i, n1, n2),
        }
    })
}

/// Writes the header and the rows: angles as short as they can be written, reflectances
/// with six decimals.
pub fn write_table(
    rows: impl IntoIterator<Item = TableRow>,
    out: &mut impl Write,
) -> std::io::Result<()> {
    writeln!(out, "{HEADER}")?;
    for row in rows {
        // Rounded to 1e-9 degrees, so 0.1 × 3 prints as 0.3.
        let angle = format!("{:.9}", row.angle_deg);
        let angle = angle.trim_end_matches('0').trim_end_matches('.');
        writeln!(
            out,
            "{angle},{:.6},{:.6},{:.6},{:.6}",
            row.rs, row.rp, row.r_exact, row.r_schlick
        )?;
    }
    Ok(())
}

/// `--table`: prints the table for the switches' `--ior` (glass when not given) on stdout.
/// (Only the printing is here; the table and its text, `table` and `write_table`, are tested,
/// and a stdout that cannot take it by `tests/hostile.rs`.) Neither the scene nor its
/// environment map is read.
pub fn run_table(switches: &Switches, lab: &Lab) -> Result<()> {
    let ior = switches.ior.unwrap_or(TABLE_IOR);
    let rows = table(ior, lab.from_inside, lab.step);
    common::console::stdout_kept()?;
    let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
    write_table(rows, &mut stdout)
        .and_then(|()| stdout.flush())
        .context("cannot write to standard output")
}

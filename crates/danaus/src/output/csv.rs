//! CSV that explains itself: one convention for every table Danaus writes, and the
//! trajectory table `trajectory.csv` streamed one sample at a time.
//!
//! **The convention** (documented in `docs/outputs.md`): every column name is
//! `<quantity>_<unit>`, the unit being the last `_`-separated token, one of [`Unit`]'s
//! suffixes (`t_s`, `vx_mps`, `phi_r_rad`, `m_right_x_Nm`, `downstroke_flag`). Real
//! values are written as the shortest decimal text that reads back to the same `f64`
//! (`0.25`, `-1.5e-7`); flags are the integers `0` and `1`; counts are integers. A
//! non-finite value is refused with an error naming the file, line and column, never
//! written. Vectors are in F_I (NED) unless the column says otherwise (see [`COLUMNS`]).
//! [`CsvTable`] enforces the convention for any table; other writers (frames, sweeps,
//! the abdomen study) can use it with their own header.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::output::atomic::write_atomic;
use crate::trajectory::{Sample, Trajectory};

/// The unit of a column, written as the last `_`-separated token of its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Second, `s`.
    Second,
    /// Hertz, `Hz`.
    Hertz,
    /// Metre, `m`.
    Metre,
    /// Metre per second, `mps`.
    MetrePerSecond,
    /// Metre per second squared, `mps2`.
    MetrePerSecondSquared,
    /// Radian, `rad`.
    Radian,
    /// Degree, `deg` (for tables read by people; prefer radians).
    Degree,
    /// Radian per second, `radps`.
    RadianPerSecond,
    /// Kilogram, `kg`.
    Kilogram,
    /// Newton, `N`.
    Newton,
    /// Newton metre, `Nm`.
    NewtonMetre,
    /// Watt, `W`.
    Watt,
    /// Joule, `J`.
    Joule,
    /// A dimensionless real number, `nd`.
    Dimensionless,
    /// A flag written as the integer 0 or 1, `flag`.
    Flag,
    /// A count or index written as an integer, `count`.
    Count,
    /// A name (text, e.g. a model or a case), `name`.
    Name,
}

impl Unit {
    /// Every unit, for parsing.
    pub const ALL: [Unit; 17] = [
        Unit::Second,
        Unit::Hertz,
        Unit::Metre,
        Unit::MetrePerSecond,
        Unit::MetrePerSecondSquared,
        Unit::Radian,
        Unit::Degree,
        Unit::RadianPerSecond,
        Unit::Kilogram,
        Unit::Newton,
        Unit::NewtonMetre,
        Unit::Watt,
        Unit::Joule,
        Unit::Dimensionless,
        Unit::Flag,
        Unit::Count,
        Unit::Name,
    ];

    /// The suffix token in column names.
    pub const fn suffix(self) -> &'static str {
        match self {
            Unit::Second => "s",
            Unit::Hertz => "Hz",
            Unit::Metre => "m",
            Unit::MetrePerSecond => "mps",
            Unit::MetrePerSecondSquared => "mps2",
            Unit::Radian => "rad",
            Unit::Degree => "deg",
            Unit::RadianPerSecond => "radps",
            Unit::Kilogram => "kg",
            Unit::Newton => "N",
            Unit::NewtonMetre => "Nm",
            Unit::Watt => "W",
            Unit::Joule => "J",
            Unit::Dimensionless => "nd",
            Unit::Flag => "flag",
            Unit::Count => "count",
            Unit::Name => "name",
        }
    }

    /// The unit of a column name under the convention, if it has one.
    pub fn of_column(name: &str) -> Option<Unit> {
        let (quantity, suffix) = name.rsplit_once('_')?;
        if quantity.is_empty() {
            return None;
        }
        Unit::ALL.into_iter().find(|u| u.suffix() == suffix)
    }
}

/// The column name of `quantity` in `unit`: `column_name("vx", Unit::MetrePerSecond)` is
/// `vx_mps`.
pub fn column_name(quantity: &str, unit: Unit) -> String {
    format!("{quantity}_{}", unit.suffix())
}

/// One cell of a [`CsvTable`] row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// A real value: shortest round-trip decimal text; must be finite.
    Real(f64),
    /// A flag: `0` or `1`.
    Flag(bool),
    /// An integer (a count, an index).
    Int(i64),
    /// Text (a case name); quoted by the CSV writer when needed.
    Text(&'a str),
}

/// A CSV table under the [module's convention](self), streamed row by row with the `csv`
/// crate.
///
/// ```
/// use danaus::output::csv::{Cell, CsvTable};
/// let mut table = CsvTable::new(Vec::new(), "t.csv".as_ref(), &["t_s", "downstroke_flag"])?;
/// table.write_row(&[Cell::Real(0.25), Cell::Flag(true)])?;
/// let text = String::from_utf8(table.finish()?).unwrap();
/// assert_eq!(text, "t_s,downstroke_flag\n0.25,1\n");
/// # Ok::<(), danaus::Error>(())
/// ```
pub struct CsvTable<W: Write> {
    writer: csv::Writer<W>,
    header: Vec<String>,
    path: PathBuf,
    /// Line number of the next row (the header is line 1).
    line: u64,
    number: ryu::Buffer,
    integer: itoa_buffer::Buffer,
}

impl<W: Write> std::fmt::Debug for CsvTable<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvTable")
            .field("path", &self.path)
            .field("line", &self.line)
            .finish_non_exhaustive()
    }
}

/// A tiny integer formatter into a stack buffer (no allocation per cell).
mod itoa_buffer {
    use std::io::Write;

    /// Room for any `i64`.
    #[derive(Debug, Default)]
    pub struct Buffer([u8; 24]);

    impl Buffer {
        /// The decimal text of `v`.
        pub fn format(&mut self, v: i64) -> &[u8] {
            let mut cursor = std::io::Cursor::new(&mut self.0[..]);
            // 24 bytes hold the 20 characters of i64::MIN.
            let _ = write!(cursor, "{v}");
            let n = cursor.position() as usize;
            &self.0[..n]
        }
    }
}

fn csv_err(path: &Path, e: csv::Error) -> Error {
    match e.into_kind() {
        csv::ErrorKind::Io(source) => Error::Write {
            path: path.to_path_buf(),
            source,
        },
        other => Error::Write {
            path: path.to_path_buf(),
            source: std::io::Error::other(format!("{other:?}")),
        },
    }
}

impl<W: Write> CsvTable<W> {
    /// Starts a table on `out` and writes `header`; `path` names the file in errors.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the file and column when a header name has no unit
    /// suffix of [`Unit`] or is repeated; [`Error::Write`] when writing fails.
    pub fn new(out: W, path: &Path, header: &[&str]) -> Result<Self> {
        for (i, name) in header.iter().enumerate() {
            if Unit::of_column(name).is_none() {
                return Err(Error::Invalid(format!(
                    "{}: column {} `{name}` has no unit suffix (`<quantity>_<unit>`)",
                    path.display(),
                    i + 1
                )));
            }
            if header[..i].contains(name) {
                return Err(Error::Invalid(format!(
                    "{}: column `{name}` appears twice",
                    path.display()
                )));
            }
        }
        let mut writer = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(out);
        writer.write_record(header).map_err(|e| csv_err(path, e))?;
        Ok(Self {
            writer,
            header: header.iter().map(|s| s.to_string()).collect(),
            path: path.to_path_buf(),
            line: 2,
            number: ryu::Buffer::new(),
            integer: itoa_buffer::Buffer::default(),
        })
    }

    /// The column names.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Writes one row, one cell per column.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the file, line and column when the row has the wrong
    /// length or a real value is not finite (nothing of the row is written then);
    /// [`Error::Write`] when writing fails.
    pub fn write_row(&mut self, cells: &[Cell<'_>]) -> Result<()> {
        if cells.len() != self.header.len() {
            return Err(Error::Invalid(format!(
                "{} line {}: {} values for {} columns",
                self.path.display(),
                self.line,
                cells.len(),
                self.header.len()
            )));
        }
        if let Some(i) = cells
            .iter()
            .position(|c| matches!(c, Cell::Real(v) if !v.is_finite()))
        {
            return Err(Error::Invalid(format!(
                "{} line {} column {}: {:?} is not finite",
                self.path.display(),
                self.line,
                self.header[i],
                cells[i]
            )));
        }
        for c in cells {
            let r = match *c {
                Cell::Real(v) => self.writer.write_field(self.number.format_finite(v)),
                Cell::Flag(b) => self.writer.write_field(if b { "1" } else { "0" }),
                Cell::Int(v) => self.writer.write_field(self.integer.format(v)),
                Cell::Text(s) => self.writer.write_field(s),
            };
            r.map_err(|e| csv_err(&self.path, e))?;
        }
        self.writer
            .write_record(None::<&[u8]>)
            .map_err(|e| csv_err(&self.path, e))?;
        self.line += 1;
        Ok(())
    }

    /// Flushes the table and returns the output.
    ///
    /// # Errors
    /// [`Error::Write`] naming the file when flushing fails.
    pub fn finish(self) -> Result<W> {
        let path = self.path;
        self.writer
            .into_inner()
            .map_err(|e| csv_err(&path, csv::Error::from(e.into_error())))
    }
}

/// The columns of `trajectory.csv`, in order: time, position, velocity (F_I, NED), then
/// the acceleration (F_I), the thorax attitude (3-2-1 Euler angles), angular velocity
/// (F_B), the wing angles, the abdomen pitch, the downstroke flag, the total aerodynamic
/// and inertial coupling forces (F_I), each wing's aerodynamic force (F_R, F_L) and moment
/// about its root, the aerodynamic power of each wing, the joint torques of eq. (61) (F_B),
/// the joint powers and the kinetic energy.
pub const COLUMNS: &[&str] = &[
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_mps",
    "vy_mps",
    "vz_mps",
    "ax_mps2",
    "ay_mps2",
    "az_mps2",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "omega_x_radps",
    "omega_y_radps",
    "omega_z_radps",
    "phi_r_rad",
    "theta_r_rad",
    "psi_r_rad",
    "phi_l_rad",
    "theta_l_rad",
    "psi_l_rad",
    "theta_a_rad",
    "downstroke_flag",
    "f_aero_x_N",
    "f_aero_y_N",
    "f_aero_z_N",
    "f_coupling_x_N",
    "f_coupling_y_N",
    "f_coupling_z_N",
    "f_right_x_N",
    "f_right_y_N",
    "f_right_z_N",
    "f_left_x_N",
    "f_left_y_N",
    "f_left_z_N",
    "m_right_x_Nm",
    "m_right_y_Nm",
    "m_right_z_Nm",
    "m_left_x_Nm",
    "m_left_y_Nm",
    "m_left_z_Nm",
    "power_right_W",
    "power_left_W",
    "tau_r_x_Nm",
    "tau_r_y_Nm",
    "tau_r_z_Nm",
    "tau_l_x_Nm",
    "tau_l_y_Nm",
    "tau_l_z_Nm",
    "tau_a_x_Nm",
    "tau_a_y_Nm",
    "tau_a_z_Nm",
    "joint_power_r_W",
    "joint_power_l_W",
    "joint_power_a_W",
    "kinetic_energy_J",
];

/// Number of columns of `trajectory.csv`.
pub const NCOLUMNS: usize = 57;
const _: () = assert!(COLUMNS.len() == NCOLUMNS);

/// The cells of one `trajectory.csv` row, in the order of [`COLUMNS`].
pub fn row(s: &Sample) -> [Cell<'static>; NCOLUMNS] {
    let mut v = [Cell::Real(0.0); NCOLUMNS];
    let e = s.euler_angles();
    let wings = [
        s.right_wing.phi,
        s.right_wing.theta,
        s.right_wing.psi,
        s.left_wing.phi,
        s.left_wing.theta,
        s.left_wing.psi,
        s.abdomen_pitch,
    ];
    let before_flag: [&[f64]; 7] = [
        &[s.t],
        s.position.as_slice(),
        s.velocity.as_slice(),
        s.acceleration.as_slice(),
        &e,
        s.angular_velocity.as_slice(),
        &wings,
    ];
    let powers = [s.right_aero_power, s.left_aero_power];
    let after_flag: [&[f64]; 13] = [
        s.aero_force.as_slice(),
        s.coupling_force.as_slice(),
        s.right_load.force.as_slice(),
        s.left_load.force.as_slice(),
        s.right_load.moment.as_slice(),
        s.left_load.moment.as_slice(),
        &powers,
        s.joint_torques[0].as_slice(),
        s.joint_torques[1].as_slice(),
        s.joint_torques[2].as_slice(),
        &s.joint_power,
        std::slice::from_ref(&s.kinetic_energy),
        &[],
    ];
    let mut k = 0;
    for x in before_flag.iter().flat_map(|xs| xs.iter()) {
        v[k] = Cell::Real(*x);
        k += 1;
    }
    v[k] = Cell::Flag(s.is_downstroke());
    k += 1;
    for x in after_flag.iter().flat_map(|xs| xs.iter()) {
        v[k] = Cell::Real(*x);
        k += 1;
    }
    debug_assert_eq!(k, NCOLUMNS);
    v
}

/// `trajectory.csv` streamed one [`Sample`] at a time.
#[derive(Debug)]
pub struct TrajectoryCsv<W: Write> {
    table: CsvTable<W>,
}

impl<W: Write> TrajectoryCsv<W> {
    /// Starts the table on `out` (`path` names it in errors) and writes the header.
    ///
    /// # Errors
    /// [`Error::Write`] when writing fails.
    pub fn new(out: W, path: &Path) -> Result<Self> {
        Ok(Self {
            table: CsvTable::new(out, path, COLUMNS)?,
        })
    }

    /// Writes the row of `s`.
    ///
    /// # Errors
    /// [`Error::Simulation`] at `s.t` naming the column when a value is not finite (the
    /// row is not written); [`Error::Write`] when writing fails.
    pub fn push(&mut self, s: &Sample) -> Result<()> {
        let cells = row(s);
        if let Some(i) = cells
            .iter()
            .position(|c| matches!(c, Cell::Real(v) if !v.is_finite()))
        {
            return Err(Error::Simulation {
                t: s.t,
                message: format!("column {} is not finite ({:?})", COLUMNS[i], cells[i]),
            });
        }
        self.table.write_row(&cells)
    }

    /// Flushes and returns the output.
    ///
    /// # Errors
    /// [`Error::Write`] when flushing fails.
    pub fn finish(self) -> Result<W> {
        self.table.finish()
    }
}

/// Writes `trajectory` to `path` atomically. Refuses non-finite values (naming the
/// column and time) rather than writing NaN; nothing is written then.
///
/// # Errors
/// As [`TrajectoryCsv::push`].
pub fn write_trajectory_csv(path: &Path, trajectory: &Trajectory) -> Result<()> {
    write_atomic(path, |w| {
        let mut csv = TrajectoryCsv::new(w, path)?;
        for s in &trajectory.samples {
            csv.push(s)?;
        }
        csv.finish().map(|_| ())
    })
}

#[cfg(test)]
#[path = "csv_tests.rs"]
mod tests;

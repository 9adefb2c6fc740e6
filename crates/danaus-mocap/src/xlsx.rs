//! The VICON Trajectories table saved as an Excel workbook (.xlsx), read with calamine.
//!
//! The first worksheet (or a named one) is turned into the same grid of cells as the CSV
//! export and parsed by the CSV reader's rules, so every variant and every error is the
//! same; line numbers are the sheet's row numbers.

use std::io::Cursor;
use std::path::Path;

use calamine::{Data, Reader, Xlsx};

use crate::{MocapError, Result, Trial, parse_vicon_csv};

/// Reads a trial from an .xlsx file: `sheet` by name, or the first worksheet.
pub fn read_vicon_xlsx(path: &Path, sheet: Option<&str>) -> Result<Trial> {
    let bytes = std::fs::read(path).map_err(|source| MocapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_vicon_xlsx(&bytes, &path.display().to_string(), sheet)
}

/// Parses the bytes of an .xlsx workbook; `source_name` appears in errors.
pub fn parse_vicon_xlsx(bytes: &[u8], source_name: &str, sheet: Option<&str>) -> Result<Trial> {
    let format = |reason: String| MocapError::Format {
        source_name: source_name.to_string(),
        line: 0,
        reason,
    };
    let mut book: Xlsx<_> = Xlsx::new(Cursor::new(bytes))
        .map_err(|e| format(format!("not a readable .xlsx workbook: {e}")))?;
    let range = match sheet {
        Some(name) => book
            .worksheet_range(name)
            .map_err(|e| format(format!("worksheet {name:?}: {e}")))?,
        None => book
            .worksheet_range_at(0)
            .ok_or_else(|| format("the workbook has no worksheet".into()))?
            .map_err(|e| format(format!("first worksheet: {e}")))?,
    };
    let (row0, col0) = range.start().unwrap_or((0, 0));
    let mut text = String::new();
    for _ in 0..row0 {
        text.push('\n');
    }
    for row in range.rows() {
        let mut cells: Vec<String> = vec![String::new(); col0 as usize];
        cells.extend(row.iter().map(cell_text));
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    parse_vicon_csv(&text, source_name)
}

/// A cell as the CSV export would have written it (delimiters inside text are blanked so
/// they cannot shift columns).
fn cell_text(cell: &Data) -> String {
    match cell {
        Data::Empty => String::new(),
        Data::Int(i) => i.to_string(),
        Data::Float(v) => v.to_string(),
        Data::String(s) | Data::DateTimeIso(s) | Data::DurationIso(s) => {
            s.replace([',', ';', '\n', '\r'], " ")
        }
        Data::Bool(b) => b.to_string(),
        Data::DateTime(d) => format!("datetime {}", d.as_f64()),
        Data::Error(e) => format!("#{e:?}"),
    }
}

//! The VICON Trajectories table saved as an Excel workbook (.xlsx), read with calamine.
//!
//! The first worksheet (or a named one) is turned into the same grid of cells as the CSV
//! export and parsed by the CSV reader's rules, so every variant and every error is the
//! same; line numbers are the sheet's row numbers.

use std::io::Cursor;
use std::path::Path;

use calamine::{DataRef, Reader, Xlsx};

use crate::{MocapError, Result, Trial};

/// Most rows read from a sheet (Excel's own limit, 1 048 576).
pub const MAX_ROWS: u32 = 1 << 20;
/// Most columns read: `Frame`, `Sub Frame` and 1000 markers.
pub const MAX_COLUMNS: u32 = 2 + 3 * 1000;
/// Most non-empty cells read (a 12-marker trial at 200 Hz for 20 minutes).
pub const MAX_CELLS: usize = 10_000_000;

/// Reads a trial from an .xlsx file: `sheet` by name, or the first worksheet.
///
/// # Errors
/// [`MocapError::Io`] if the file cannot be read, otherwise as [`parse_vicon_xlsx`].
pub fn read_vicon_xlsx(path: &Path, sheet: Option<&str>) -> Result<Trial> {
    let bytes = std::fs::read(path).map_err(|source| MocapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_vicon_xlsx(&bytes, &path.display().to_string(), sheet)
}

/// Parses the bytes of an .xlsx workbook; `source_name` appears in errors.
///
/// The cells are streamed, and a cell beyond [`MAX_ROWS`] or [`MAX_COLUMNS`], or more than
/// [`MAX_CELLS`] cells, is an error before anything of that size is allocated: a text row
/// costs only as many bytes as its own last cell's column.
///
/// # Errors
/// [`MocapError::Format`] (line 0) for a workbook calamine cannot read or a missing sheet,
/// [`MocapError::TooLarge`] past a limit, otherwise as [`crate::parse_vicon_csv`] with the sheet's
/// row numbers as lines (the CSV rules, except that a row may omit its trailing empty
/// cells, which a spreadsheet does not store).
pub fn parse_vicon_xlsx(bytes: &[u8], source_name: &str, sheet: Option<&str>) -> Result<Trial> {
    let format = |reason: String| MocapError::Format {
        source_name: source_name.to_string(),
        line: 0,
        reason,
    };
    let too_large = |what: &str, limit: usize| MocapError::TooLarge {
        source_name: source_name.to_string(),
        what: what.to_string(),
        limit,
    };
    let mut book: Xlsx<_> = Xlsx::new(Cursor::new(bytes))
        .map_err(|e| format(format!("not a readable .xlsx workbook: {e}")))?;
    let name = match sheet {
        Some(name) => name.to_string(),
        None => book
            .sheet_names()
            .first()
            .cloned()
            .ok_or_else(|| format("the workbook has no worksheet".into()))?,
    };
    let mut reader = book
        .worksheet_cells_reader(&name)
        .map_err(|e| format(format!("worksheet {name:?}: {e}")))?;
    let mut cells: Vec<(u32, u32, String)> = Vec::new();
    while let Some(cell) = reader
        .next_cell()
        .map_err(|e| format(format!("worksheet {name:?}: {e}")))?
    {
        let (row, col) = cell.get_position();
        if row >= MAX_ROWS {
            return Err(too_large("rows", MAX_ROWS as usize));
        }
        if col >= MAX_COLUMNS {
            return Err(too_large("columns", MAX_COLUMNS as usize));
        }
        let text = cell_text(cell.get_value());
        if text.is_empty() {
            continue;
        }
        if cells.len() == MAX_CELLS {
            return Err(too_large("non-empty cells", MAX_CELLS));
        }
        cells.push((row, col, text));
    }
    cells.sort_by_key(|&(row, col, _)| (row, col));
    let mut text = String::new();
    let mut at = (0u32, 0u32);
    for (row, col, cell) in &cells {
        while at.0 < *row {
            text.push('\n');
            at = (at.0 + 1, 0);
        }
        while at.1 < *col {
            text.push(',');
            at.1 += 1;
        }
        text.push_str(cell);
    }
    text.push('\n');
    crate::vicon_csv::parse_table(&text, source_name, true)
}

/// A cell as the CSV export would have written it (delimiters inside text are blanked so
/// they cannot shift columns).
fn cell_text(cell: &DataRef) -> String {
    match cell {
        DataRef::Empty => String::new(),
        DataRef::Int(i) => i.to_string(),
        DataRef::Float(v) => v.to_string(),
        DataRef::String(s) | DataRef::DateTimeIso(s) | DataRef::DurationIso(s) => {
            s.replace([',', ';', '\n', '\r'], " ")
        }
        DataRef::SharedString(s) => s.replace([',', ';', '\n', '\r'], " "),
        DataRef::Bool(b) => b.to_string(),
        DataRef::DateTime(d) => format!("datetime {}", d.as_f64()),
        DataRef::Error(e) => format!("#{e:?}"),
    }
}

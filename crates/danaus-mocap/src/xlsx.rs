//! The VICON Trajectories table saved as an Excel workbook (.xlsx), read with calamine.
//!
//! The first worksheet (or a named one) is turned into the same grid of cells as the CSV
//! export and parsed by the CSV reader's rules, so every variant and every error is the
//! same; line numbers are the sheet's row numbers.

use std::io::Cursor;
use std::path::Path;

use calamine::{DataRef, Reader, Xlsx};

use crate::{MocapError, Result, Trial};

pub use crate::xlsx_limits::{MAX_CELLS, MAX_COLUMNS, MAX_ROWS, XlsxLimits};

/// Reads a trial from an .xlsx file: `sheet` by name, or the first worksheet.
///
/// # Errors
/// As [`crate::input::read_file`] (not a regular file, more than
/// [`crate::input::MAX_FILE_BYTES`]), otherwise as [`parse_vicon_xlsx`].
pub fn read_vicon_xlsx(path: &Path, sheet: Option<&str>) -> Result<Trial> {
    let bytes = crate::input::read_file(path, crate::input::MAX_FILE_BYTES)?;
    parse_vicon_xlsx(&bytes, &path.display().to_string(), sheet)
}

/// Parses the bytes of an .xlsx workbook with the default [`XlsxLimits`]; `source_name`
/// appears in errors.
///
/// The archive is inflated once, counting, before calamine reads it ([`XlsxLimits`]); then
/// the cells are streamed, and a cell beyond [`MAX_ROWS`] or [`MAX_COLUMNS`], or more than
/// [`MAX_CELLS`] cells, is an error before anything of that size is allocated: a text row
/// costs only as many bytes as its own last cell's column. Two cells at the same
/// reference are an error naming it (their texts would run together, `568` and `1` as
/// `5681`).
///
/// # Errors
/// [`MocapError::Format`] (line 0) for a workbook calamine cannot read or a missing sheet,
/// (the sheet's row) for a repeated cell reference, [`MocapError::TooLarge`] past a limit,
/// otherwise as [`crate::parse_vicon_csv`] with the sheet's row numbers as lines (the CSV
/// rules, except that a row may omit its trailing empty cells, which a spreadsheet does
/// not store).
pub fn parse_vicon_xlsx(bytes: &[u8], source_name: &str, sheet: Option<&str>) -> Result<Trial> {
    parse_vicon_xlsx_with(bytes, source_name, sheet, &XlsxLimits::default())
}

/// [`parse_vicon_xlsx`] with the given limits.
///
/// ```
/// use danaus_mocap::xlsx::{XlsxLimits, parse_vicon_xlsx_with};
/// let tight = XlsxLimits { unzipped_bytes: 10, ..XlsxLimits::default() };
/// let not_zip = parse_vicon_xlsx_with(b"PK\x03\x04", "t.xlsx", None, &tight);
/// assert!(not_zip.is_err());
/// ```
///
/// # Errors
/// As [`parse_vicon_xlsx`].
pub fn parse_vicon_xlsx_with(
    bytes: &[u8],
    source_name: &str,
    sheet: Option<&str>,
    limits: &XlsxLimits,
) -> Result<Trial> {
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
    crate::xlsx_limits::check_archive(bytes, source_name, limits)?;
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
    // Cell texts in one arena, cells as (row, column, start, end) into it.
    let mut arena = String::new();
    let mut cells: Vec<(u32, u32, usize, usize)> = Vec::new();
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
        if cells.len() == limits.cells {
            return Err(too_large("non-empty cells", limits.cells));
        }
        if arena.len() + text.len() > limits.table_bytes {
            return Err(too_large("bytes of cell text", limits.table_bytes));
        }
        let start = arena.len();
        arena.push_str(&text);
        cells.push((row, col, start, arena.len()));
    }
    cells.sort_by_key(|&(row, col, _, _)| (row, col));
    if let Some(w) = cells
        .windows(2)
        .find(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
    {
        let (row, col) = (w[0].0, w[0].1);
        return Err(MocapError::Format {
            source_name: source_name.to_string(),
            line: row as usize + 1,
            reason: format!(
                "cell {}{} appears twice (holding {:?} and {:?}); a cell reference may occur once",
                column_name(col),
                row + 1,
                &arena[w[0].2..w[0].3],
                &arena[w[1].2..w[1].3]
            ),
        });
    }
    let mut text = String::new();
    let mut at = (0u32, 0u32);
    for &(row, col, start, end) in &cells {
        // Rows and columns skipped become delimiters: bounded before they are written.
        let gap = if at.0 < row {
            (row - at.0) as usize + col as usize
        } else {
            (col - at.1) as usize
        };
        if text.len() + gap + (end - start) + 1 > limits.table_bytes {
            return Err(too_large(
                "bytes of the table as CSV text",
                limits.table_bytes,
            ));
        }
        while at.0 < row {
            text.push('\n');
            at = (at.0 + 1, 0);
        }
        while at.1 < col {
            text.push(',');
            at.1 += 1;
        }
        text.push_str(&arena[start..end]);
    }
    drop(arena);
    text.push('\n');
    crate::vicon_csv::parse_table(&text, source_name, true)
}

/// The spreadsheet name of 0-based column `col` (`A`, ..., `Z`, `AA`, ...).
fn column_name(col: u32) -> String {
    let mut name = Vec::new();
    let mut c = col as u64 + 1;
    while c > 0 {
        name.push(b'A' + ((c - 1) % 26) as u8);
        c = (c - 1) / 26;
    }
    name.reverse();
    String::from_utf8(name).expect("ASCII letters")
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

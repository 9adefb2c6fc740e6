//! Reader for the VICON Nexus "Trajectories" CSV export.
//!
//! Layout (one section; others such as `Devices`, `Model Outputs`, `Joints` may precede or
//! follow it, separated by blank lines, and are skipped):
//!
//! ```text
//! Trajectories
//! 200,Hz                      (or "200" or "200 Hz")
//! ,,LW1,,,LW2,,, ...          (names, optionally "Subject:LW1")
//! Frame,Sub Frame,X,Y,Z,X,Y,Z ...
//! ,,mm,mm,mm, ...             (mm, cm or m, per column)
//! 1,0,512.5,601.25,290.0, ...
//! ```
//!
//! Gaps are empty cells. The delimiter is `,` or `;` (detected from the first line; with `;`
//! a decimal comma is accepted). A last line without a line terminator that is shorter than
//! the header (a write cut short) is dropped with a warning in [`Trial::warnings`]; every other
//! short or long row is a [`MocapError::ColumnCount`] error naming the line.
//!
//! Never silently wrong (docs/reliability.md):
//! - the table ends at a blank line only where a new section (or nothing) follows: a blank
//!   line with data rows after it is a [`MocapError::Format`] naming it (VICON separates
//!   sections by one blank line and never puts one inside a section);
//! - a second `Trajectories` section, or markers of two subjects (`A:T1`, `B:T1`), is a
//!   [`MocapError::Format`]: one trial of one subject per file;
//! - a coordinate beyond [`MAX_COORDINATE`] (1 km) is a [`MocapError::OutOfRange`] naming
//!   the cell, before it can overflow a wing-plane fit;
//! - after a blank line only the end of the file or a section title (a non-numeric first
//!   cell alone on its line) may follow: a row such as `98.0,0,...`, `,0,...` or a repeated
//!   header row is a [`MocapError::Format`] naming both lines;
//! - the rate row's unit is `Hz` or `kHz` (or absent: Hz), anything else an error, and the
//!   rate lies within [`crate::trial::MIN_RATE`]..=[`crate::trial::MAX_RATE`];
//! - the frame span (gaps included) is checked against [`crate::trial::MAX_FRAMES`] and
//!   [`crate::trial::MAX_SAMPLES`] before a gap is allocated ([`MocapError::TooLarge`]
//!   naming the line).
//!
//! Reading is one pass over the lines (time and memory linear in the file);
//! [`read_vicon_csv`] reads at most [`crate::input::MAX_FILE_BYTES`] of a regular file.

use std::path::Path;

use crate::{LengthUnit, MocapError, Result, Trial, Vec3};

/// The largest run of absent frame numbers recorded as gaps; a larger jump is an error
/// (a corrupt frame number, not a recording).
pub const MAX_FRAME_JUMP: i64 = 100_000;

pub use crate::trial::MAX_COORDINATE;

/// Reads a VICON Trajectories CSV file. Positions are converted to metres.
///
/// # Errors
/// As [`crate::input::read_file`] (not a regular file, more than
/// [`crate::input::MAX_FILE_BYTES`]), otherwise as [`parse_vicon_csv`].
pub fn read_vicon_csv(path: &Path) -> Result<Trial> {
    let bytes = crate::input::read_file(path, crate::input::MAX_FILE_BYTES)?;
    parse_vicon_csv(
        &String::from_utf8_lossy(&bytes),
        &path.display().to_string(),
    )
}

/// Parses the text of a VICON Trajectories CSV export; `source_name` appears in errors.
///
/// ```
/// let text = "Trajectories\n200,Hz\n,,T1,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n";
/// let trial = danaus_mocap::parse_vicon_csv(text, "t.csv").unwrap();
/// assert_eq!(trial.markers, ["T1"]);
/// assert_eq!(trial.positions[0][0].unwrap().z, 3e-3);
/// ```
///
/// # Errors
/// A [`MocapError`] naming `source_name` and the line: [`MocapError::Format`] (layout,
/// blank line inside the data, second section, two subjects), [`MocapError::Truncated`],
/// [`MocapError::ColumnCount`], [`MocapError::NonNumeric`], [`MocapError::OutOfRange`],
/// [`MocapError::DuplicateMarker`].
pub fn parse_vicon_csv(text: &str, source_name: &str) -> Result<Trial> {
    parse_table(text, source_name, false)
}

/// The CSV reader; `sparse` (a spreadsheet, which stores no empty cells) lets rows end
/// before their last empty cells.
pub(crate) fn parse_table(text: &str, source_name: &str, sparse: bool) -> Result<Trial> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let terminated = text.ends_with('\n');
    let mut lines: Vec<&str> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    if terminated {
        lines.pop();
    }
    let first = lines
        .iter()
        .find(|l| !l.trim().is_empty())
        .copied()
        .unwrap_or("");
    let delimiter = if first.matches(';').count() > first.matches(',').count() {
        ';'
    } else {
        ','
    };
    let table = Table {
        lines: &lines,
        delimiter,
        source_name,
        terminated,
        sparse,
    };
    table.parse()
}

struct Table<'a> {
    lines: &'a [&'a str],
    delimiter: char,
    source_name: &'a str,
    terminated: bool,
    sparse: bool,
}

impl Table<'_> {
    fn cells(&self, i: usize) -> Vec<&str> {
        self.lines[i].split(self.delimiter).map(str::trim).collect()
    }

    /// The cells of row `i`, padded with empty cells to `width` if the table is sparse.
    fn row_cells(&self, i: usize, width: usize) -> Vec<&str> {
        let mut cells = self.cells(i);
        if self.sparse && cells.len() < width {
            cells.resize(width, "");
        }
        cells
    }

    fn blank(&self, i: usize) -> bool {
        self.lines[i]
            .split(self.delimiter)
            .all(|c| c.trim().is_empty())
    }

    fn truncated(&self, i: usize, expected: &str) -> MocapError {
        MocapError::Truncated {
            source_name: self.source_name.to_string(),
            line: i + 1,
            expected: expected.to_string(),
        }
    }

    fn format(&self, i: usize, reason: String) -> MocapError {
        MocapError::Format {
            source_name: self.source_name.to_string(),
            line: i + 1,
            reason,
        }
    }

    fn number(&self, text: &str) -> Option<f64> {
        let value = if self.delimiter == ';' {
            text.replace(',', ".").parse::<f64>().ok()
        } else {
            text.parse::<f64>().ok()
        };
        value.filter(|v| v.is_finite())
    }

    fn non_numeric(&self, i: usize, column: usize, field: String, text: &str) -> MocapError {
        MocapError::NonNumeric {
            source_name: self.source_name.to_string(),
            line: i + 1,
            column: column + 1,
            field,
            text: text.to_string(),
        }
    }

    /// Index of the first `Trajectories` title line at or after `start`.
    fn find_section(&self, start: usize) -> Option<usize> {
        let mut at_section_start = true;
        for i in start..self.lines.len() {
            if self.blank(i) {
                at_section_start = true;
                continue;
            }
            if at_section_start && self.cells(i)[0].eq_ignore_ascii_case("trajectories") {
                return Some(i);
            }
            at_section_start = false;
        }
        None
    }

    fn parse(&self) -> Result<Trial> {
        let title = self.find_section(0).ok_or_else(|| {
            self.format(
                self.lines.len().saturating_sub(1),
                "no `Trajectories` section".to_string(),
            )
        })?;
        let n_lines = self.lines.len();
        let need = |i: usize, what: &str| -> Result<Vec<&str>> {
            if i >= n_lines || self.blank(i) {
                Err(self.truncated(i.min(n_lines), what))
            } else {
                Ok(self.cells(i))
            }
        };
        // Rate row: "200,Hz", "200" or "200 Hz" (or kHz).
        let rate_line = title + 1;
        let cells = need(rate_line, "the frame-rate row")?;
        let rate = self.rate(rate_line, &cells)?;
        // Marker names.
        let names_line = title + 2;
        let cells = need(names_line, "the marker-name row")?;
        let (markers, subject) = self.marker_names(names_line, &cells)?;
        let n = markers.len();
        let width = 2 + 3 * n;
        // Frame, Sub Frame, X, Y, Z ...
        let header_line = title + 3;
        need(header_line, "the `Frame,Sub Frame,X,Y,Z` row")?;
        let cells = self.row_cells(header_line, width);
        self.check_header(header_line, &cells, n)?;
        // Units row (optional in hand-made files: if absent, millimetres).
        let mut row = title + 4;
        let mut warnings = Vec::new();
        let mut units = vec![LengthUnit::Millimetre; 3 * n];
        need(row, "the units row")?;
        let cells = self.row_cells(row, width);
        if cells[0].is_empty() && cells.len() > 2 {
            self.check_width(row, &cells, width)?;
            for (c, unit) in units.iter_mut().enumerate() {
                let text = cells.get(2 + c).copied().unwrap_or("");
                *unit = LengthUnit::parse(text).ok_or_else(|| {
                    self.format(
                        row,
                        format!("column {}: unknown length unit {text:?}", 3 + c),
                    )
                })?;
            }
            row += 1;
        } else {
            warnings.push(format!(
                "line {}: no units row, millimetres assumed",
                row + 1
            ));
        }
        // Data rows.
        let mut positions: Vec<Vec<Option<Vec3>>> = vec![Vec::new(); n];
        let mut first_frame: Option<i64> = None;
        let mut last_frame = 0i64;
        while row < n_lines {
            if self.blank(row) {
                self.check_table_end(row)?;
                break;
            }
            let cells = self.row_cells(row, width);
            let last_line = row + 1 == n_lines;
            if cells.len() < width && last_line && !self.terminated {
                warnings.push(format!(
                    "line {}: trailing partial line ({} of {width} columns) dropped",
                    row + 1,
                    cells.len()
                ));
                break;
            }
            self.check_width(row, &cells, width)?;
            let frame = self.integer(row, 0, "Frame", cells[0])?;
            let sub = self.integer(row, 1, "Sub Frame", cells[1])?;
            if sub != 0 {
                return Err(self.format(
                    row,
                    format!("sub frame {sub}: only sub frame 0 is supported"),
                ));
            }
            // The span this row makes (gaps included), checked before any of it is
            // allocated; going back and jumping too far are the errors below.
            if let Some(first) = first_frame
                && frame > last_frame
                && frame - last_frame <= MAX_FRAME_JUMP
            {
                crate::trial::check_size(self.source_name, (frame - first + 1) as u64, n as u64)
                    .map_err(|e| self.at_line(row, e))?;
            }
            match first_frame {
                None => first_frame = Some(frame),
                Some(_) if frame <= last_frame => {
                    return Err(self.format(
                        row,
                        format!("frame {frame} does not follow frame {last_frame}"),
                    ));
                }
                Some(_) if frame - last_frame > MAX_FRAME_JUMP => {
                    return Err(self.format(
                        row,
                        format!("frame {frame} jumps more than {MAX_FRAME_JUMP} frames past frame {last_frame}"),
                    ));
                }
                Some(_) if frame > last_frame + 1 => {
                    warnings.push(format!(
                        "line {}: frames {}..={} absent, recorded as gaps",
                        row + 1,
                        last_frame + 1,
                        frame - 1
                    ));
                    for column in positions.iter_mut() {
                        column.resize(column.len() + (frame - last_frame - 1) as usize, None);
                    }
                }
                Some(_) => {}
            }
            last_frame = frame;
            for (m, column) in positions.iter_mut().enumerate() {
                let mut p = [0.0; 3];
                let mut present = 0;
                for (a, value) in p.iter_mut().enumerate() {
                    let c = 2 + 3 * m + a;
                    let text = cells[c];
                    if text.is_empty() {
                        continue;
                    }
                    let field = || format!("{} {}", markers[m], ["X", "Y", "Z"][a]);
                    *value = self
                        .number(text)
                        .ok_or_else(|| self.non_numeric(row, c, field(), text))?
                        * units[3 * m + a].to_metres();
                    if value.abs() > MAX_COORDINATE {
                        return Err(MocapError::OutOfRange {
                            source_name: self.source_name.to_string(),
                            line: row + 1,
                            column: c + 1,
                            field: field(),
                            text: text.to_string(),
                            limit: MAX_COORDINATE,
                        });
                    }
                    present += 1;
                }
                column.push(match present {
                    3 => Some(Vec3::from(p)),
                    0 => None,
                    _ => {
                        warnings.push(format!(
                            "line {}: marker {} has only {present} of 3 coordinates, taken as a gap",
                            row + 1,
                            markers[m]
                        ));
                        None
                    }
                });
            }
            row += 1;
        }
        let first_frame =
            first_frame.ok_or_else(|| self.truncated(row, "at least one data row"))?;
        let mut trial = Trial::new(self.source_name, rate, first_frame, markers, positions)?;
        trial.subject = subject;
        trial.warnings = warnings;
        Ok(trial)
    }

    /// A blank line at `row` ends the table only if what follows is nothing or the title
    /// line of another section (a non-numeric first cell and nothing else, as `Devices`);
    /// anything else after it (a data row, a frame number like `98.0`, an empty frame
    /// cell, a repeated header block) is an error, as is a second `Trajectories` section.
    fn check_table_end(&self, row: usize) -> Result<()> {
        let next = (row + 1..self.lines.len()).find(|&i| !self.blank(i));
        if let Some(i) = next {
            let cells = self.cells(i);
            let title = !cells[0].is_empty()
                && self.number(cells[0]).is_none()
                && cells[1..].iter().all(|c| c.is_empty());
            if !title {
                let what = if cells[0].parse::<i64>().is_ok() {
                    "a data row"
                } else {
                    "not a section title"
                };
                return Err(self.format(
                    row,
                    format!(
                        "blank line inside the data rows (they continue at line {}, {what}: {:?}); VICON exports have none",
                        i + 1,
                        abbreviate(self.lines[i])
                    ),
                ));
            }
        }
        if let Some(i) = self.find_section(row) {
            return Err(self.format(
                i,
                "a second `Trajectories` section; export one trial per file".to_string(),
            ));
        }
        Ok(())
    }

    /// The sampling rate of the rate row `cells` (Hz): a number, then a unit `Hz` or
    /// `kHz` (any case) in the same cell (`200 Hz`) or the next (`200,Hz`), or no unit
    /// (Hz); nothing else on the row. Within [`crate::trial::MIN_RATE`]..=[`MAX_RATE`].
    ///
    /// [`MAX_RATE`]: crate::trial::MAX_RATE
    fn rate(&self, row: usize, cells: &[&str]) -> Result<f64> {
        let first = cells[0];
        let unit_cell = cells.get(1).copied().unwrap_or("");
        // The unit in the first cell is its trailing letters, unless the next cell has it
        // (then the first must be a number alone: `2e,Hz` is no rate).
        let (number, unit) = if unit_cell.is_empty() {
            let letters = first.len()
                - first
                    .trim_end_matches(|c: char| c.is_ascii_alphabetic())
                    .len();
            let (number, unit) = first.split_at(first.len() - letters);
            (number.trim(), unit)
        } else if first.ends_with(|c: char| c.is_ascii_alphabetic())
            && self.number(first).is_none()
            && self
                .number(
                    first
                        .trim_end_matches(|c: char| c.is_ascii_alphabetic())
                        .trim(),
                )
                .is_some()
            && first
                .trim_end_matches(|c: char| c.is_ascii_alphabetic())
                .ends_with(' ')
        {
            return Err(self.format(
                row,
                format!("two units for the frame rate, in {first:?} and {unit_cell:?}"),
            ));
        } else {
            (first, unit_cell)
        };
        if let Some(c) = cells.iter().skip(2).position(|c| !c.is_empty()) {
            return Err(self.format(
                row,
                format!(
                    "column {}: unexpected {:?} on the frame-rate row",
                    c + 3,
                    cells[c + 2]
                ),
            ));
        }
        let scale = match unit.to_ascii_lowercase().as_str() {
            "" | "hz" => 1.0,
            "khz" => 1e3,
            _ => {
                return Err(self.format(
                    row,
                    format!("unknown frame-rate unit {unit:?} (expected Hz or kHz)"),
                ));
            }
        };
        let value = self
            .number(number)
            .ok_or_else(|| self.non_numeric(row, 0, "frame rate".into(), first))?;
        let rate = value * scale;
        crate::trial::check_rate(self.source_name, rate).map_err(|e| self.at_line(row, e))?;
        Ok(rate)
    }

    /// A line-0 error of a trial-level check, placed at `row`.
    fn at_line(&self, row: usize, e: MocapError) -> MocapError {
        match e {
            MocapError::Format { reason, .. } => self.format(row, reason),
            MocapError::TooLarge { what, limit, .. } => MocapError::TooLarge {
                source_name: format!("{}: line {}", self.source_name, row + 1),
                what,
                limit,
            },
            other => other,
        }
    }

    fn integer(&self, row: usize, column: usize, field: &str, text: &str) -> Result<i64> {
        text.parse::<i64>()
            .ok()
            .filter(|v| v.abs() < 1 << 53)
            .ok_or_else(|| self.non_numeric(row, column, field.to_string(), text))
    }

    /// Rows may carry trailing empty cells; anything non-empty past the last marker is an
    /// error, as is a short row.
    fn check_width(&self, row: usize, cells: &[&str], width: usize) -> Result<()> {
        let used = cells
            .iter()
            .rposition(|c| !c.is_empty())
            .map_or(0, |p| p + 1);
        if cells.len() < width || used > width {
            return Err(MocapError::ColumnCount {
                source_name: self.source_name.to_string(),
                line: row + 1,
                expected: width,
                found: if used > width { used } else { cells.len() },
            });
        }
        Ok(())
    }

    fn marker_names(&self, row: usize, cells: &[&str]) -> Result<(Vec<String>, Option<String>)> {
        let mut markers: Vec<String> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        let mut subject: Option<String> = None;
        let used = cells
            .iter()
            .rposition(|c| !c.is_empty())
            .map_or(0, |p| p + 1);
        if used <= 2 {
            return Err(self.format(row, "the marker-name row names no marker".into()));
        }
        if cells[..2].iter().any(|c| !c.is_empty()) {
            return Err(self.format(
                row,
                "the marker-name row must start with two empty cells".into(),
            ));
        }
        for (j, chunk) in cells[2..used].chunks(3).enumerate() {
            let label = chunk[0];
            if label.is_empty() || chunk[1..].iter().any(|c| !c.is_empty()) {
                return Err(self.format(
                    row,
                    format!(
                        "marker names must sit every third column from column 3 (near column {})",
                        3 + 3 * j
                    ),
                ));
            }
            let (sub, name) = match label.rsplit_once(':') {
                Some((s, n)) => (Some(s.to_string()), n.trim().to_string()),
                None => (None, label.to_string()),
            };
            if name.is_empty() {
                return Err(self.format(row, format!("empty marker name in {label:?}")));
            }
            if label.contains([',', ';']) {
                return Err(self.format(
                    row,
                    format!("marker label {label:?} contains a delimiter (`,` or `;`)"),
                ));
            }
            if !seen.insert(name.clone()) {
                return Err(MocapError::DuplicateMarker {
                    source_name: self.source_name.to_string(),
                    line: row + 1,
                    name,
                });
            }
            match (&subject, sub) {
                (Some(first), Some(other)) if *first != other => {
                    return Err(self.format(
                        row,
                        format!(
                            "markers of two subjects, {first:?} and {other:?} (at {label:?}); export one subject per file"
                        ),
                    ));
                }
                (None, Some(other)) => subject = Some(other),
                _ => {}
            }
            markers.push(name);
        }
        Ok((markers, subject))
    }

    fn check_header(&self, row: usize, cells: &[&str], n: usize) -> Result<()> {
        let ok_start = cells[0].eq_ignore_ascii_case("frame")
            && cells
                .get(1)
                .is_some_and(|c| c.eq_ignore_ascii_case("sub frame"));
        if !ok_start {
            return Err(self.format(row, "expected the row `Frame,Sub Frame,X,Y,Z,...`".into()));
        }
        self.check_width(row, cells, 2 + 3 * n)?;
        for m in 0..n {
            for (a, axis) in ["X", "Y", "Z"].iter().enumerate() {
                let c = cells[2 + 3 * m + a];
                if !c.eq_ignore_ascii_case(axis) {
                    return Err(self.format(
                        row,
                        format!("column {}: expected {axis}, found {c:?}", 3 + 3 * m + a),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The first 80 characters of a line, for an error message.
fn abbreviate(line: &str) -> String {
    match line.char_indices().nth(80) {
        Some((at, _)) => format!("{}...", &line[..at]),
        None => line.to_string(),
    }
}

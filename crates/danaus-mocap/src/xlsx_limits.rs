//! The inflating pass of the .xlsx reader: every part of the archive is inflated once
//! through a counter before calamine sees the workbook, so a zip bomb, a huge inline
//! string or a shared-string table of millions of entries is refused before any of it is
//! held in memory ([`crate::xlsx::XlsxLimits`]).

use std::io::{Cursor, Read};

use crate::{MocapError, Result};

/// Most rows read from a sheet (Excel's own limit, 1 048 576).
pub const MAX_ROWS: u32 = 1 << 20;
/// Most columns read: `Frame`, `Sub Frame` and 1000 markers.
pub const MAX_COLUMNS: u32 = 2 + 3 * 1000;
/// Most non-empty cells read (a 12-marker trial at 200 Hz for 20 minutes).
pub const MAX_CELLS: usize = 10_000_000;

/// The resource limits of the .xlsx reader, checked while the archive is inflated (a zip
/// declares its sizes, but nothing makes them true, so every limit counts the bytes that
/// really come out). [`XlsxLimits::default`] holds the documented values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct XlsxLimits {
    /// Most bytes all parts of the workbook may inflate to (default 1 GiB: a sheet of
    /// [`MAX_CELLS`] cells of about 40 bytes of XML each takes 0.4 GB).
    pub unzipped_bytes: u64,
    /// Most bytes the shared-string table (`xl/sharedStrings.xml`) may inflate to; it is
    /// held in memory whole (default 64 MiB).
    pub shared_strings_bytes: u64,
    /// Most entries of the shared-string table (default 1 000 000: a VICON table's texts
    /// are its titles, labels and units, a few per marker).
    pub shared_strings: usize,
    /// Most bytes of text between two tags of any part (default 64 KiB), which bounds every
    /// single cell value, an inline string as well as a shared one; a VICON cell holds a
    /// number or a label of a few bytes.
    pub text_run: usize,
    /// Most non-empty cells (default [`MAX_CELLS`]).
    pub cells: usize,
    /// Most bytes of the table as CSV text, empty cells' delimiters included (default
    /// [`crate::input::MAX_FILE_BYTES`], the CSV reader's own file limit).
    pub table_bytes: usize,
}

impl Default for XlsxLimits {
    fn default() -> Self {
        Self {
            unzipped_bytes: 1 << 30,
            shared_strings_bytes: 64 << 20,
            shared_strings: 1_000_000,
            text_run: 64 << 10,
            cells: MAX_CELLS,
            table_bytes: crate::input::MAX_FILE_BYTES as usize,
        }
    }
}

/// The counters of one part's bytes as they stream past.
struct Scan {
    /// Bytes since the last `<` or `>`: a text between tags, or a tag with its attributes.
    run: usize,
    /// Inside a tag.
    in_tag: bool,
    /// The tag's name so far (at most 16 bytes are kept).
    name: Vec<u8>,
    /// The name is complete (or the tag is not a start tag: `</`, `<?`, `<!`).
    name_done: bool,
    /// The tag is not a start tag.
    ignore: bool,
    /// Start (or empty-element) tags named `si` (any namespace prefix): shared strings.
    si: usize,
}

impl Scan {
    fn new() -> Self {
        Self {
            run: 0,
            in_tag: false,
            name: Vec::new(),
            name_done: false,
            ignore: false,
            si: 0,
        }
    }

    /// Feeds `bytes`; `Err` when a run between `<` and `>` exceeds `max_run` bytes.
    fn feed(&mut self, bytes: &[u8], max_run: usize) -> std::result::Result<(), ()> {
        for &b in bytes {
            match b {
                b'<' => {
                    self.in_tag = true;
                    self.name.clear();
                    self.name_done = false;
                    self.ignore = false;
                    self.run = 0;
                }
                b'>' => {
                    if self.in_tag && !self.ignore {
                        let local = match self.name.iter().rposition(|&c| c == b':') {
                            Some(p) => &self.name[p + 1..],
                            None => &self.name[..],
                        };
                        if local == b"si" {
                            self.si += 1;
                        }
                    }
                    self.in_tag = false;
                    self.run = 0;
                }
                _ => {
                    self.run += 1;
                    if self.run > max_run {
                        return Err(());
                    }
                    if self.in_tag && !self.name_done {
                        if self.name.is_empty() && matches!(b, b'/' | b'?' | b'!') {
                            self.ignore = true;
                            self.name_done = true;
                        } else if b.is_ascii_whitespace() || b == b'/' {
                            self.name_done = true;
                        } else if self.name.len() < 16 {
                            self.name.push(b);
                        } else {
                            self.ignore = true;
                            self.name_done = true;
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// Inflates every part of the workbook `bytes` through the counters of `limits`.
///
/// # Errors
/// [`MocapError::Format`] (line 0) for an archive the zip reader refuses,
/// [`MocapError::TooLarge`] naming the part and the limit it passes.
pub(crate) fn check_archive(bytes: &[u8], source_name: &str, limits: &XlsxLimits) -> Result<()> {
    let format = |reason: String| MocapError::Format {
        source_name: source_name.to_string(),
        line: 0,
        reason,
    };
    let too_large = |what: String, limit: u64| MocapError::TooLarge {
        source_name: source_name.to_string(),
        what,
        limit: usize::try_from(limit).unwrap_or(usize::MAX),
    };
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|e| format(format!("not a readable .xlsx workbook: {e}")))?;
    let mut total: u64 = 0;
    let mut buffer = vec![0u8; 64 << 10];
    for i in 0..archive.len() {
        let mut part = archive
            .by_index(i)
            .map_err(|e| format(format!("not a readable .xlsx workbook: part {i}: {e}")))?;
        let name = part
            .name()
            .map_or_else(|_| format!("part {i}"), |n| n.into_owned());
        let shared = name.to_ascii_lowercase().ends_with("sharedstrings.xml");
        let mut scan = Scan::new();
        let mut size: u64 = 0;
        loop {
            let n = part
                .read(&mut buffer)
                .map_err(|e| format(format!("part {name}: cannot inflate: {e}")))?;
            if n == 0 {
                break;
            }
            size += n as u64;
            total += n as u64;
            if total > limits.unzipped_bytes {
                return Err(too_large(
                    "bytes inflated from the workbook".into(),
                    limits.unzipped_bytes,
                ));
            }
            if shared && size > limits.shared_strings_bytes {
                return Err(too_large(
                    format!("bytes in {name}"),
                    limits.shared_strings_bytes,
                ));
            }
            scan.feed(&buffer[..n], limits.text_run).map_err(|_| {
                too_large(
                    format!("bytes between two tag delimiters of {name} (one cell value or tag)"),
                    limits.text_run as u64,
                )
            })?;
            if shared && scan.si > limits.shared_strings {
                return Err(too_large(
                    format!("shared strings in {name}"),
                    limits.shared_strings as u64,
                ));
            }
        }
    }
    Ok(())
}

//! Records written one line at a time as they are produced, each line flushed, so that a run
//! stopped half-way (Ctrl-C, a time limit, `| head`) keeps every record it printed.

use std::io::Write;

use super::{Format, Record, csv_header, csv_line};

/// A writer of records in `jsonl` or `csv` (with the header before the first record), one
/// flushed line per record.
///
/// ```
/// use pp_cli::record::{Format, RecordStream};
/// let mut out = Vec::new();
/// let mut stream = RecordStream::new(&mut out, Format::Csv).unwrap();
/// stream.finish().unwrap(); // no record: the header alone, as `to_csv(&[])` writes it
/// assert_eq!(String::from_utf8(out).unwrap(), pp_cli::record::to_csv(&[]).unwrap());
/// assert!(RecordStream::new(Vec::new(), Format::Table).is_none());
/// ```
#[derive(Debug)]
pub struct RecordStream<W: Write> {
    out: W,
    format: Format,
    started: bool,
}

impl<W: Write> RecordStream<W> {
    /// A stream for `format`, or `None` for the formats that need every record first (the
    /// aligned table groups them by query, the OMPL log by planner).
    pub fn new(out: W, format: Format) -> Option<Self> {
        matches!(format, Format::Jsonl | Format::Csv).then_some(RecordStream { out, format, started: false })
    }

    /// Writes one record as a line (after the CSV header, the first time) and flushes.
    ///
    /// # Errors
    /// When the writer fails, or the record cannot be serialised.
    pub fn write(&mut self, record: &Record) -> std::io::Result<()> {
        let mut text = String::new();
        if !self.started && self.format == Format::Csv {
            text.push_str(&csv_header());
        }
        self.started = true;
        let line = match self.format {
            Format::Csv => csv_line(record),
            _ => serde_json::to_string(record).map(|mut s| {
                s.push('\n');
                s
            }),
        };
        text.push_str(&line.map_err(std::io::Error::other)?);
        self.out.write_all(text.as_bytes())?;
        self.out.flush()
    }

    /// Ends the stream: a CSV stream of no record still gets its header.
    ///
    /// # Errors
    /// When the writer fails.
    pub fn finish(&mut self) -> std::io::Result<()> {
        if !self.started && self.format == Format::Csv {
            self.started = true;
            self.out.write_all(csv_header().as_bytes())?;
        }
        self.out.flush()
    }
}

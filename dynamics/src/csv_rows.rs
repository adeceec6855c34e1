//! The crate's CSV inputs (damping and spring tables) read with the `csv` crate: one exact
//! header line, then rows of fields; blank lines and surrounding spaces do not count.

/// What is wrong with a CSV input, before its values are checked.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum CsvRowsError {
    /// No line at all.
    Empty,
    /// The first line is not the expected header.
    Header(String),
    /// A data row (1-based) has the wrong number of fields.
    FieldCount { row: usize, found: usize },
    /// A data row the reader cannot read (invalid UTF-8).
    Unreadable { row: usize, message: String },
}

/// The data rows of `text` (1-based row numbers and their fields) after checking that its first
/// line is `header` and that every row has as many fields.
pub(crate) fn data_rows(
    text: &str,
    header: &str,
) -> Result<Vec<(usize, Vec<String>)>, CsvRowsError> {
    let text = text.trim_start_matches('\u{feff}');
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let columns = header.split(',').count();
    let mut records = reader.records();
    let first = match records.next() {
        None => return Err(CsvRowsError::Empty),
        Some(r) => r.map_err(|e| CsvRowsError::Header(e.to_string()))?,
    };
    let found: Vec<&str> = first.iter().collect();
    if found.join(",") != header {
        return Err(CsvRowsError::Header(found.join(",")));
    }
    let mut rows = Vec::new();
    for (i, record) in records.enumerate() {
        let row = i + 1;
        let record = record.map_err(|e| CsvRowsError::Unreadable {
            row,
            message: e.to_string(),
        })?;
        if record.len() != columns {
            return Err(CsvRowsError::FieldCount {
                row,
                found: record.len(),
            });
        }
        rows.push((row, record.iter().map(str::to_string).collect()));
    }
    Ok(rows)
}

//! CSV documents in memory: a header and rows of numbers, each written as
//! [`crate::output::sink::field`] writes it (nine decimals, scientific).

use crate::error::HemoptError;
use crate::output::sink::field;

/// Rows of CSV (a header and records) as bytes.
pub fn csv_bytes(header: &[&str], rows: &[Vec<f64>]) -> Result<Vec<u8>, HemoptError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let conv = |e: csv::Error| HemoptError::Output {
        path: "csv".into(),
        message: e.to_string(),
    };
    w.write_record(header).map_err(conv)?;
    for r in rows {
        w.write_record(r.iter().map(|&v| field(v))).map_err(conv)?;
    }
    w.into_inner().map_err(|e| HemoptError::Output {
        path: "csv".into(),
        message: e.to_string(),
    })
}

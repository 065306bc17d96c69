//! CSV documents in memory: a header and rows, numbers written as
//! [`crate::output::sink::field`] writes them (nine decimals, scientific).
//! Every header names a quantity and its unit (`peak_seat_accel_m_s2`,
//! `engine_speed_rpm`); `docs/outputs.md` lists every column.

use crate::error::HemoptError;
use crate::output::sink::field;

/// Rows of numbers under `header`, as bytes.
pub fn csv_bytes(header: &[&str], rows: &[Vec<f64>]) -> Result<Vec<u8>, HemoptError> {
    csv_records(
        header,
        rows.iter().map(|r| r.iter().map(|&v| field(v)).collect()),
    )
}

/// Rows of fields already written as text (names, counts, numbers through
/// [`field`]) under `header`, as bytes.
pub fn csv_records<I>(header: &[&str], rows: I) -> Result<Vec<u8>, HemoptError>
where
    I: IntoIterator<Item = Vec<String>>,
{
    let mut w = csv::Writer::from_writer(Vec::new());
    let conv = |e: csv::Error| HemoptError::Output {
        path: "csv".into(),
        message: e.to_string(),
    };
    w.write_record(header).map_err(conv)?;
    for r in rows {
        w.write_record(&r).map_err(conv)?;
    }
    w.into_inner().map_err(|e| HemoptError::Output {
        path: "csv".into(),
        message: e.to_string(),
    })
}

/// A column-name part made of `label`: lower-case letters and digits, other
/// runs of characters as one `_` (`"optimized in model No. 2"` →
/// `optimized_in_model_no_2`).
pub fn column_key(label: &str) -> String {
    let mut s = String::with_capacity(label.len());
    for c in label.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.is_empty() && !s.ends_with('_') {
            s.push('_');
        }
    }
    while s.ends_with('_') {
        s.pop();
    }
    s
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn column_keys_keep_letters_and_digits_and_join_the_rest_by_one_underscore() {
        assert_eq!(
            column_key("optimized in model No. 2"),
            "optimized_in_model_no_2"
        );
        assert_eq!(column_key("original"), "original");
        assert_eq!(column_key("  K_r x0.5 "), "k_r_x0_5");
    }

    #[test]
    fn text_and_number_rows_read_back_under_their_header() {
        let bytes = csv_records(
            &["parameter", "value_n_per_m"],
            [vec!["k_r".to_string(), field(2.5e5)]],
        )
        .unwrap();
        let mut r = csv::Reader::from_reader(&bytes[..]);
        assert_eq!(r.headers().unwrap(), vec!["parameter", "value_n_per_m"]);
        let row = r.records().next().unwrap().unwrap();
        assert_eq!(&row[0], "k_r");
        assert_eq!(row[1].parse::<f64>().unwrap(), 2.5e5);
    }
}

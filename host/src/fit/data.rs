//! Measured dynamic stiffness read from CSV files: which columns are which
//! (named with their units in the header), every cell checked, every bad one
//! named by file, line and column.
//!
//! A file holds one or more amplitudes (an amplitude column), or one amplitude
//! given beside its name on the command line (`FILE.csv@1.0`, in mm). The CSV
//! that `hemopt dynstiff` writes is read as it is.

use std::path::{Path, PathBuf};

use crate::dynstiff::{MAX_AMPLITUDE_MM, MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ};
use crate::error::{bound, num, HemoptError};

/// The option that names the data files, in messages.
pub const OPTION: &str = "--data";

/// One measured point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Index of the file in the order given.
    pub file: usize,
    /// Line of the file the point is on (from 1; the header is line 1).
    pub line: u64,
    /// Displacement amplitude (mm).
    pub amplitude_mm: f64,
    /// Excitation frequency (Hz).
    pub frequency_hz: f64,
    /// |K| (N/m).
    pub stiffness_n_per_m: f64,
    /// Loss angle (degrees).
    pub loss_angle_deg: f64,
}

/// A data file as given on the command line: its path and, for a file without
/// an amplitude column, the amplitude (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    /// The file.
    pub path: PathBuf,
    /// The amplitude of every row (mm), from `FILE@A`.
    pub amplitude_mm: Option<f64>,
}

impl Source {
    /// `FILE` or `FILE@A`: the text after the last `@` is the amplitude in mm
    /// when it reads as a number; otherwise the whole text is the path.
    pub fn parse(text: &str) -> Result<Source, HemoptError> {
        if let Some((path, amp)) = text.rsplit_once('@') {
            if let Ok(a) = amp.trim().parse::<f64>() {
                if !(a.is_finite() && a > 0.0 && a <= MAX_AMPLITUDE_MM) {
                    return Err(input(format!(
                        "{text}: the amplitude after `@` is {} mm: allowed (0, {}]",
                        num(a),
                        num(MAX_AMPLITUDE_MM)
                    )));
                }
                return Ok(Source {
                    path: PathBuf::from(path),
                    amplitude_mm: Some(a),
                });
            }
        }
        Ok(Source {
            path: PathBuf::from(text),
            amplitude_mm: None,
        })
    }
}

fn input(message: String) -> HemoptError {
    HemoptError::Input {
        field: OPTION.into(),
        message,
    }
}

/// A quantity the fit reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Frequency,
    Amplitude,
    Stiffness,
    LossAngle,
}

/// The column names each quantity is read from, with the unit the name says
/// and the factor from it to hemopt's unit (Hz, mm, N/m, degrees).
const COLUMNS: [(Quantity, &str, &str, f64); 8] = [
    (Quantity::Frequency, "frequency_hz", "Hz", 1.0),
    (Quantity::Amplitude, "amplitude_mm", "mm", 1.0),
    (Quantity::Amplitude, "amplitude_m", "m", 1e3),
    (Quantity::Stiffness, "stiffness_n_per_m", "N/m", 1.0),
    (Quantity::Stiffness, "stiffness_n_per_mm", "N/mm", 1e3),
    (Quantity::Stiffness, "stiffness_kn_per_m", "kN/m", 1e3),
    (Quantity::LossAngle, "loss_angle_deg", "degrees", 1.0),
    (
        Quantity::LossAngle,
        "loss_angle_rad",
        "rad",
        180.0 / std::f64::consts::PI,
    ),
];

/// The accepted names of `q`'s columns, for messages.
fn names_of(q: Quantity) -> String {
    let names: Vec<&str> = COLUMNS
        .iter()
        .filter(|(k, ..)| *k == q)
        .map(|(_, n, ..)| *n)
        .collect();
    names.join(" or ")
}

/// Where a quantity is in a file: column index, its header, its unit, the
/// factor to hemopt's unit.
#[derive(Debug, Clone, Copy)]
struct Located {
    index: usize,
    header: &'static str,
    unit: &'static str,
    factor: f64,
}

fn locate(
    shown: &str,
    headers: &csv::StringRecord,
    q: Quantity,
) -> Result<Option<Located>, HemoptError> {
    let mut found: Option<Located> = None;
    for (index, h) in headers.iter().enumerate() {
        let h = h.trim().to_ascii_lowercase();
        for &(k, name, unit, factor) in COLUMNS.iter().filter(|(k, ..)| *k == q) {
            if h == name {
                if let Some(first) = found {
                    return Err(input(format!(
                        "{shown}: columns {} and {name} both give the {}: keep one",
                        first.header,
                        describe(k)
                    )));
                }
                found = Some(Located {
                    index,
                    header: name,
                    unit,
                    factor,
                });
            }
        }
    }
    Ok(found)
}

/// The start of a column name that says which quantity it holds.
fn prefix(q: Quantity) -> &'static str {
    match q {
        Quantity::Frequency => "frequency",
        Quantity::Amplitude => "amplitude",
        Quantity::Stiffness => "stiffness",
        Quantity::LossAngle => "loss_angle",
    }
}

/// Refuse a column named for a quantity the fit reads in a unit it does not
/// know (`frequency_rpm`): read as another column, it would be silently
/// ignored. Columns of other names (`storage_n_per_m`, notes) are ignored.
fn check_units(shown: &str, headers: &csv::StringRecord) -> Result<(), HemoptError> {
    for (index, h) in headers.iter().enumerate() {
        let h = h.trim().to_ascii_lowercase();
        let known = COLUMNS.iter().any(|(_, name, ..)| *name == h);
        let claimed = [
            Quantity::Frequency,
            Quantity::Amplitude,
            Quantity::Stiffness,
            Quantity::LossAngle,
        ]
        .into_iter()
        .find(|q| h.starts_with(prefix(*q)));
        if let (false, Some(q)) = (known, claimed) {
            return Err(input(format!(
                "{shown} line 1, column {} ({h}): not a unit hemopt reads for the {}; name it {}",
                index + 1,
                describe(q),
                names_of(q)
            )));
        }
    }
    Ok(())
}

/// Refuse a header that is one column holding the others behind another
/// separator (`frequency_hz;stiffness_n_per_m;…`, as spreadsheets with a
/// decimal comma write them), naming the separator: read with commas, its
/// columns would be refused one by one under a misleading name.
fn check_separator(shown: &str, headers: &csv::StringRecord) -> Result<(), HemoptError> {
    let (Some(only), 1) = (headers.get(0), headers.len()) else {
        return Ok(());
    };
    for (sep, name) in [(';', "semicolons (;)"), ('\t', "tabs"), ('|', "bars (|)")] {
        if only.contains(sep) {
            return Err(input(format!(
                "{shown} line 1: the columns are separated by {name}; hemopt reads comma-separated files (`,` between columns, `.` as the decimal point): save it as such"
            )));
        }
    }
    Ok(())
}

fn describe(q: Quantity) -> &'static str {
    match q {
        Quantity::Frequency => "frequency",
        Quantity::Amplitude => "amplitude",
        Quantity::Stiffness => "stiffness |K|",
        Quantity::LossAngle => "loss angle",
    }
}

/// Read every file; the points in file order, then row order.
pub fn read(sources: &[Source]) -> Result<Vec<Measurement>, HemoptError> {
    if sources.is_empty() {
        return Err(input(
            "give at least one file of measured dynamic stiffness".into(),
        ));
    }
    for (k, s) in sources.iter().enumerate() {
        if let Some(t) = sources
            .iter()
            .take(k)
            .find(|t| crate::output::identity::same_file(&t.path, &s.path))
        {
            let twice = if t.path == s.path {
                format!("{} is given twice", s.path.display())
            } else {
                format!(
                    "{} and {} are the same file",
                    t.path.display(),
                    s.path.display()
                )
            };
            return Err(input(format!("{twice}: give each file once")));
        }
    }
    let mut out = Vec::new();
    for (file, s) in sources.iter().enumerate() {
        out.extend(read_one(file, s)?);
    }
    Ok(out)
}

fn read_one(file: usize, source: &Source) -> Result<Vec<Measurement>, HemoptError> {
    let text = read_text(&source.path)?;
    parse(
        file,
        &source.path.display().to_string(),
        &text,
        source.amplitude_mm,
    )
}

/// The points of CSV `text` laid out as a data file (a header naming the
/// columns with their units, then rows), read and checked as [`read`] reads a
/// file; `shown` names it in messages, `amplitude_mm` is the amplitude of
/// every row of a table without an amplitude column (mm, in `(0, 10]`). What
/// a caller holding the table in memory (the Python package) reads it with.
pub fn from_text(
    shown: &str,
    text: &str,
    amplitude_mm: Option<f64>,
) -> Result<Vec<Measurement>, HemoptError> {
    if let Some(a) = amplitude_mm {
        if !(a.is_finite() && a > 0.0 && a <= MAX_AMPLITUDE_MM) {
            return Err(input(format!(
                "{shown}: the amplitude is {} mm: allowed (0, {}]",
                num(a),
                num(MAX_AMPLITUDE_MM)
            )));
        }
    }
    if text.trim().is_empty() {
        return Err(input(format!(
            "{shown} is empty: give a header and rows of data"
        )));
    }
    parse(0, shown, text, amplitude_mm)
}

fn parse(
    file: usize,
    shown: &str,
    text: &str,
    amplitude_mm: Option<f64>,
) -> Result<Vec<Measurement>, HemoptError> {
    let shown = shown.to_string();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| input(format!("{shown}: {}", csv_text(&e))))?
        .clone();
    check_separator(&shown, &headers)?;
    check_units(&shown, &headers)?;
    let column = |q: Quantity| -> Result<Located, HemoptError> {
        locate(&shown, &headers, q)?.ok_or_else(|| {
            input(format!(
                "{shown} has no {} column: give one named {}",
                describe(q),
                names_of(q)
            ))
        })
    };
    let freq = column(Quantity::Frequency)?;
    let stiff = column(Quantity::Stiffness)?;
    let loss = column(Quantity::LossAngle)?;
    let amp = match (locate(&shown, &headers, Quantity::Amplitude)?, amplitude_mm) {
        (Some(c), None) => Some(c),
        (None, Some(_)) => None,
        (Some(c), Some(_)) => {
            return Err(input(format!(
                "{shown} has an amplitude column ({}): drop the `@` amplitude after its name",
                c.header
            )))
        }
        (None, None) => {
            return Err(input(format!(
                "{shown} has no amplitude column: add one named {}, or give the amplitude in mm after the name ({shown}@1.0)",
                names_of(Quantity::Amplitude)
            )))
        }
    };
    let mut out = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| input(format!("{shown}: {}", csv_text(&e))))?;
        let line = record.position().map_or(0, csv::Position::line);
        let cell = |c: Located| -> Result<f64, HemoptError> {
            let raw = record.get(c.index).unwrap_or("");
            let at = format!("{shown} line {line}, column {}", c.header);
            if raw.is_empty() {
                return Err(input(format!("{at}: the cell is empty")));
            }
            let v: f64 = raw
                .parse()
                .map_err(|_| input(format!("{at}: `{raw}` is not a number")))?;
            if !v.is_finite() {
                return Err(input(format!("{at}: {raw} is not a finite number")));
            }
            Ok(v * c.factor)
        };
        let within = |c: Located, v: f64, lo: f64, hi: f64, open_lo: bool| {
            let ok = if open_lo { v > lo } else { v >= lo } && v <= hi;
            if ok {
                Ok(v)
            } else {
                let open = if open_lo { "(" } else { "[" };
                Err(input(format!(
                    "{shown} line {line}, column {}: {} is out of range: allowed {open}{}, {}] {}",
                    c.header,
                    num(v / c.factor),
                    bound(lo / c.factor),
                    bound(hi / c.factor),
                    c.unit
                )))
            }
        };
        let frequency_hz = within(freq, cell(freq)?, MIN_FREQUENCY_HZ, MAX_FREQUENCY_HZ, false)?;
        let stiffness_n_per_m = within(stiff, cell(stiff)?, 0.0, 1e12, true)?;
        let loss_angle_deg = within(loss, cell(loss)?, -180.0, 180.0, false)?;
        let amplitude_mm = match amp {
            Some(c) => within(c, cell(c)?, 0.0, MAX_AMPLITUDE_MM, true)?,
            None => amplitude_mm.unwrap_or(f64::NAN),
        };
        out.push(Measurement {
            file,
            line,
            amplitude_mm,
            frequency_hz,
            stiffness_n_per_m,
            loss_angle_deg,
        });
    }
    if out.is_empty() {
        return Err(input(format!("{shown} has a header but no rows of data")));
    }
    Ok(out)
}

fn read_text(path: &Path) -> Result<String, HemoptError> {
    let shown = path.display();
    let bytes =
        crate::output::input::read_bounded(OPTION, path, crate::output::input::DATA_MAX_BYTES)?;
    let text =
        String::from_utf8(bytes).map_err(|_| input(format!("{shown} is not text (UTF-8)")))?;
    if text.trim().is_empty() {
        return Err(input(format!(
            "{shown} is empty: give a header and rows of data"
        )));
    }
    Ok(text)
}

/// A CSV reader's error on one line, with the line number when known.
fn csv_text(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => {
            let line = pos.as_ref().map_or(0, csv::Position::line);
            format!("line {line} has {len} cells where the header has {expected_len}")
        }
        csv::ErrorKind::Utf8 { pos, .. } => {
            let line = pos.as_ref().map_or(0, csv::Position::line);
            format!("line {line} is not text (UTF-8)")
        }
        _ => e.to_string().replace('\n', " "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_amplitude_after_the_last_at_sign_is_taken_in_millimetres() {
        let s = Source::parse("a@b/sweep.csv@0.5").unwrap();
        assert_eq!(s.path, PathBuf::from("a@b/sweep.csv"));
        assert_eq!(s.amplitude_mm, Some(0.5));
        let s = Source::parse("a@b.csv").unwrap();
        assert_eq!(s.path, PathBuf::from("a@b.csv"));
        assert_eq!(s.amplitude_mm, None);
        assert!(Source::parse("d.csv@0").is_err());
        assert!(Source::parse("d.csv@11").is_err());
    }

    #[test]
    fn units_in_the_header_are_converted_to_hemopts() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.csv");
        std::fs::write(
            &p,
            "Frequency_Hz, amplitude_m, stiffness_kn_per_m, loss_angle_rad, note\n10, 0.001, 500, 0.5, x\n",
        )
        .unwrap();
        let m = read(&[Source {
            path: p,
            amplitude_mm: None,
        }])
        .unwrap();
        assert_eq!(m.len(), 1);
        let m = m[0];
        assert_eq!(m.line, 2);
        assert!((m.amplitude_mm - 1.0).abs() < 1e-12);
        assert!((m.stiffness_n_per_m - 5e5).abs() < 1e-6);
        assert!((m.loss_angle_deg - 0.5f64.to_degrees()).abs() < 1e-12);
    }
}

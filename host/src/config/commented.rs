//! `config --print-default`: the configuration as TOML with a comment above every
//! key. The `[hem]` and `[design]` tables write their own (unit, allowed range,
//! meaning, source from the core's parameter list); every other key gets the doc
//! comment of its field, which says its meaning and unit — read from the JSON
//! schema schemars derives from the types, so the comment is the documentation
//! of the code and cannot drift from it — written as TOML comments with
//! toml_edit.

use serde_json::Value;
use toml_edit::{DocumentMut, Item, Table};

use super::Config;

/// The schema of the property `key` of the object schema `obj`.
fn property<'a>(obj: &'a Value, key: &str) -> Option<&'a Value> {
    obj.get("properties")?.get(key)
}

/// `s` with a `$ref` followed to its definition (the description stays on `s`).
fn resolve<'a>(s: &'a Value, defs: &'a Value) -> &'a Value {
    s.get("$ref")
        .and_then(Value::as_str)
        .and_then(|r| r.strip_prefix("#/$defs/"))
        .and_then(|name| defs.get(name))
        .unwrap_or(s)
}

/// `# line` for each line of `text`.
fn comment(text: &str) -> String {
    text.lines()
        .map(|l| format!("# {}\n", l.trim()).replace("# \n", "#\n"))
        .collect()
}

/// Put the description of each key of `table` above it, from the object schema
/// `obj`, and go down into its tables.
fn annotate(table: &mut Table, obj: &Value, defs: &Value) {
    let keys: Vec<String> = table.iter().map(|(k, _)| k.to_string()).collect();
    for key in keys {
        let Some(prop) = property(obj, &key) else {
            continue;
        };
        let text = prop
            .get("description")
            .and_then(Value::as_str)
            .map(comment)
            .unwrap_or_default();
        let inner = resolve(prop, defs);
        match table.get_mut(&key) {
            Some(Item::Table(t)) => {
                t.decor_mut().set_prefix(format!("\n{text}"));
                annotate(t, inner, defs);
            }
            Some(Item::ArrayOfTables(list)) => {
                let items = inner.get("items").map_or(inner, |i| resolve(i, defs));
                for (k, t) in list.iter_mut().enumerate() {
                    if k == 0 {
                        t.decor_mut().set_prefix(format!("\n{text}"));
                        annotate(t, items, defs);
                    }
                }
            }
            Some(_) => {
                if let Some(mut k) = table.key_mut(&key) {
                    k.leaf_decor_mut().set_prefix(text);
                }
            }
            None => {}
        }
    }
}

/// The whole configuration as commented TOML.
pub fn commented_toml(cfg: &Config) -> String {
    let mut rest = toml::Table::try_from(cfg).unwrap_or_default();
    rest.remove("hem");
    rest.remove("design");
    let plain = toml::to_string(&rest).unwrap_or_default();
    let body = match plain.parse::<DocumentMut>() {
        Ok(mut doc) => {
            let schema =
                serde_json::to_value(schemars::schema_for!(super::RawConfig)).unwrap_or_default();
            let defs = schema.get("$defs").cloned().unwrap_or(Value::Null);
            annotate(doc.as_table_mut(), &schema, &defs);
            doc.to_string()
        }
        Err(_) => plain,
    };
    format!(
        "# hemopt configuration: every key optional; give a changed subset with --config FILE.\n\
         # Units are SI unless the key names its unit; docs/parameters.md gives the sources.\n\n\
         {}\n{}\n{}",
        cfg.hem.to_commented_toml(),
        cfg.design.to_commented_toml(),
        body.trim_start()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_of_the_default_has_a_comment_and_the_text_reads_back() {
        let cfg = Config::default();
        let text = commented_toml(&cfg);
        let back = Config::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, cfg);
        // Every `key = value` line (outside arrays of tables after their first
        // entry) has a comment line or a key line of the same table above it
        // that is itself commented: check that every key line follows a comment.
        let mut seen_tables = std::collections::BTreeSet::new();
        let mut skip = false;
        let mut prev = "";
        for line in text.lines() {
            let l = line.trim();
            if l.starts_with('[') {
                // The second and later entries of an array of tables repeat
                // the keys of the first, which carries the comments.
                skip = l.starts_with("[[") && !seen_tables.insert(l.to_string());
            } else if !skip && l.contains(" = ") && !l.starts_with('#') {
                assert!(
                    prev.trim_start().starts_with('#'),
                    "`{l}` has no comment above it:\n{text}"
                );
            }
            prev = line;
        }
        for key in [
            "crank_radius_m",
            "rtol",
            "budget",
            "stiffness_n_per_m",
            "mass_kg",
        ] {
            assert!(text.contains(&format!("\n{key} = ")), "{key}");
        }
    }
}

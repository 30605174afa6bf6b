//! Scenario fields by dotted path (`pair.helix_angle_deg`,
//! `dynamics.pinion.mass_kg`): read one, or get a copy of the scenario with
//! some set. Used by `geardyn evolve FIELD` and the Python package's
//! `Scenario.__getitem__` and `Scenario.replace`.
//!
//! A changed scenario goes through the TOML parser and [`Scenario::parse`]'s
//! checks again, so a value set here is validated exactly as one written in a
//! file: the error names the field, the value and what is allowed.

use crate::scenario::{Scenario, ScenarioError};

/// A field value: what a TOML value can be.
pub type FieldValue = toml::Value;

impl Scenario {
    /// The scenario as a TOML value tree (every field, defaults filled in).
    pub fn to_value(&self) -> toml::Value {
        toml::Value::try_from(self).expect("a scenario serializes to TOML")
    }

    /// The scenario as TOML text (every field, defaults filled in; no
    /// comments). [`Scenario::parse`] reads it back to an equal scenario.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a scenario serializes to TOML")
    }

    /// The value at dotted `path`; an error names the first missing key and
    /// the keys that exist there.
    pub fn field(&self, path: &str) -> Result<FieldValue, ScenarioError> {
        let root = self.to_value();
        let mut node = &root;
        let keys: Vec<&str> = path.split('.').collect();
        for (i, k) in keys.iter().enumerate() {
            node = child(node, path, &keys[..i], k)?;
        }
        Ok(node.clone())
    }

    /// Every dotted path of a leaf value (numbers, strings, booleans,
    /// arrays), in file order. The `[[fault]]` tables are not included.
    pub fn field_paths(&self) -> Vec<String> {
        fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
            match v {
                toml::Value::Table(t) => {
                    for (k, v) in t {
                        let p = if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        };
                        walk(&p, v, out);
                    }
                }
                _ => out.push(prefix.to_string()),
            }
        }
        let mut root = self.to_value();
        if let toml::Value::Table(t) = &mut root {
            t.remove("fault");
        }
        let mut out = Vec::new();
        walk("", &root, &mut out);
        out
    }

    /// A copy with each `(path, value)` set (`None` removes an optional key,
    /// so that it takes its default), checked again as a whole scenario.
    ///
    /// The value is converted to the type of the field it replaces: a whole
    /// float for an integer field, an integer for a float field. A key that
    /// is absent (an optional one left out) is inserted as given; the parser
    /// then rejects it if the scenario has no such field.
    pub fn with_fields(
        &self,
        changes: &[(String, Option<FieldValue>)],
    ) -> Result<Scenario, ScenarioError> {
        let mut root = self.to_value();
        for (path, value) in changes {
            set(&mut root, path, value.as_ref())?;
        }
        let text = toml::to_string(&root).map_err(|e| ScenarioError(e.to_string()))?;
        let what: Vec<String> = changes
            .iter()
            .map(|(p, v)| match v {
                Some(v) => format!("{p} = {v}"),
                None => format!("{p} removed"),
            })
            .collect();
        Scenario::parse(&text, &format!("scenario with {}", what.join(", ")))
    }

    /// A copy with the numeric field at `path` set to `value`; the field
    /// must be present and numeric.
    pub fn with_field(&self, path: &str, value: f64) -> Result<Scenario, ScenarioError> {
        match self.field(path)? {
            toml::Value::Float(_) | toml::Value::Integer(_) => {}
            _ => return Err(ScenarioError(format!("`{path}` is not a number"))),
        }
        self.with_fields(&[(path.to_string(), Some(toml::Value::Float(value)))])
    }
}

fn child<'a>(
    node: &'a toml::Value,
    path: &str,
    above: &[&str],
    key: &str,
) -> Result<&'a toml::Value, ScenarioError> {
    let toml::Value::Table(table) = node else {
        return Err(ScenarioError(format!(
            "`{path}`: `{}` is not a table",
            above.join(".")
        )));
    };
    table.get(key).ok_or_else(|| {
        let known: Vec<&String> = table.keys().collect();
        ScenarioError(format!(
            "`{path}`: no field `{key}` here; fields: {known:?}"
        ))
    })
}

fn set(
    root: &mut toml::Value,
    path: &str,
    value: Option<&toml::Value>,
) -> Result<(), ScenarioError> {
    let keys: Vec<&str> = path.split('.').collect();
    let (last, parents) = keys.split_last().expect("split yields one key at least");
    let mut node = root;
    for (i, k) in parents.iter().enumerate() {
        child(node, path, &parents[..i], k)?;
        node = node
            .as_table_mut()
            .and_then(|t| t.get_mut(*k))
            .expect("checked by child");
    }
    let toml::Value::Table(table) = node else {
        return Err(ScenarioError(format!(
            "`{path}`: `{}` is not a table",
            parents.join(".")
        )));
    };
    let Some(value) = value else {
        table.remove(*last);
        return Ok(());
    };
    let converted = match (table.get(*last), value) {
        (Some(toml::Value::Table(_)), _) => {
            return Err(ScenarioError(format!(
                "`{path}` is a table; set its fields (`{path}.<field>`)"
            )))
        }
        (Some(toml::Value::Float(_)), toml::Value::Integer(n)) => toml::Value::Float(*n as f64),
        (Some(toml::Value::Integer(_)), toml::Value::Float(f)) => {
            if f.fract() != 0.0 || !f.is_finite() {
                return Err(ScenarioError(format!(
                    "invalid `{path}` = {f}: must be a whole number"
                )));
            }
            toml::Value::Integer(*f as i64)
        }
        (_, v) => v.clone(),
    };
    if let toml::Value::Float(f) = converted {
        if !f.is_finite() {
            return Err(ScenarioError(format!(
                "invalid `{path}` = {f}: must be a finite number"
            )));
        }
    }
    table.insert(last.to_string(), converted);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_read_and_set_by_path() {
        let s = Scenario::builtin();
        assert_eq!(
            s.field("pair.helix_angle_deg").unwrap(),
            toml::Value::Float(s.pair.helix_angle_deg)
        );
        let t = s
            .with_fields(&[
                (
                    "pair.helix_angle_deg".into(),
                    Some(toml::Value::Integer(25)),
                ),
                ("pair.pinion.teeth".into(), Some(toml::Value::Float(31.0))),
            ])
            .unwrap();
        assert_eq!(t.pair.helix_angle_deg, 25.0);
        assert_eq!(t.pair.pinion.teeth, 31);
        // Everything else is unchanged.
        let mut back = t.clone();
        back.pair.helix_angle_deg = s.pair.helix_angle_deg;
        back.pair.pinion.teeth = s.pair.pinion.teeth;
        assert_eq!(back, s);
    }

    #[test]
    fn bad_fields_and_values_are_named() {
        let s = Scenario::builtin();
        let e = s.field("pair.modul_mm").unwrap_err().0;
        assert!(
            e.contains("modul_mm") && e.contains("normal_module_mm"),
            "{e}"
        );
        let e = s.with_field("dynamics.pinion.mass_kg", -1.0).unwrap_err().0;
        assert!(
            e.contains("dynamics.pinion.mass_kg") && e.contains("-1") && e.contains("positive"),
            "{e}"
        );
        let e = s.with_field("pair.pinion.teeth", 29.5).unwrap_err().0;
        assert!(
            e.contains("pair.pinion.teeth") && e.contains("whole"),
            "{e}"
        );
        let e = s.with_field("pair", 1.0).unwrap_err().0;
        assert!(e.contains("`pair` is not a number"), "{e}");
        let e = s
            .with_fields(&[("pair".into(), Some(toml::Value::Float(1.0)))])
            .unwrap_err()
            .0;
        assert!(e.contains("table"), "{e}");
        let e = s.with_field("load.torque_nm", f64::NAN).unwrap_err().0;
        assert!(e.contains("load.torque_nm") && e.contains("finite"), "{e}");
    }

    #[test]
    fn optional_keys_insert_and_remove() {
        let s = Scenario::builtin();
        let t = s
            .with_fields(&[(
                "dynamics.pinion.inertia_kg_m2".into(),
                Some(toml::Value::Float(0.5)),
            )])
            .unwrap();
        assert_eq!(t.dynamics.pinion.inertia_kg_m2, Some(0.5));
        let u = t
            .with_fields(&[("dynamics.pinion.inertia_kg_m2".into(), None)])
            .unwrap();
        assert_eq!(
            u.dynamics.pinion.inertia_kg_m2,
            s.dynamics.pinion.inertia_kg_m2
        );
        let e = s
            .with_fields(&[(
                "dynamics.pinion.colour".into(),
                Some(toml::Value::Float(1.0)),
            )])
            .unwrap_err()
            .0;
        assert!(e.contains("colour"), "{e}");
    }

    #[test]
    fn paths_cover_every_leaf_and_round_trip() {
        let s = Scenario::builtin();
        let paths = s.field_paths();
        assert!(paths.contains(&"pair.pinion.teeth".to_string()));
        assert!(paths.contains(&"stiffness.model".to_string()));
        for p in &paths {
            let v = s.field(p).unwrap();
            let t = s.with_fields(&[(p.clone(), Some(v))]).unwrap();
            assert_eq!(t, s, "{p}");
        }
        assert_eq!(Scenario::parse(&s.to_toml(), "t").unwrap(), s);
    }
}

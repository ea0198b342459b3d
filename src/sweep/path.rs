//! Config paths: `bubble.mass_kg`, `damping[0].zeta`, `hydro.drag.model` — dotted keys with
//! array indices, set into the TOML table of a run config. Whether the field exists and the
//! value fits is decided by the config's own parser and validation (unknown fields refused).

use super::error::SweepError;

/// One step of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// A parsed config path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigPath {
    /// The text as written.
    pub text: String,
    /// Its steps.
    pub segments: Vec<Segment>,
}

impl std::fmt::Display for ConfigPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl ConfigPath {
    /// Parses `a.b[2].c`; `field` names the path's place in the sweep file for messages.
    pub fn parse(field: &str, text: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::invalid(field, text, why.to_string());
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            let key_ok = !key.is_empty()
                && key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
            if !key_ok {
                return Err(bad(
                    "use dotted keys of letters, digits and `_`, with [i] indices (e.g. `damping[0].zeta`)",
                ));
            }
            segments.push(Segment::Key(key.to_string()));
            while !rest.is_empty() {
                let close = rest
                    .find(']')
                    .filter(|_| rest.starts_with('['))
                    .ok_or_else(|| bad("unbalanced `[`"))?;
                let index: usize = rest[1..close]
                    .parse()
                    .map_err(|_| bad("an index is a whole number ≥ 0"))?;
                segments.push(Segment::Index(index));
                rest = &rest[close + 1..];
            }
        }
        Ok(Self {
            text: text.to_string(),
            segments,
        })
    }

    /// Sets `value` at this path in `table`. Missing tables on the way are created; an index
    /// must name an existing array element (to change the number of entries, set the whole
    /// array).
    pub fn set(&self, table: &mut toml::Table, value: toml::Value) -> Result<(), String> {
        let mut current: &mut toml::Value = &mut toml::Value::Boolean(false);
        let mut root = Some(table);
        let n = self.segments.len();
        for (k, seg) in self.segments.iter().enumerate() {
            let last = k + 1 == n;
            let walked = self.walked(k);
            match seg {
                Segment::Key(key) => {
                    let t: &mut toml::Table = match root.take() {
                        Some(t) => t,
                        None => match current {
                            toml::Value::Table(t) => t,
                            other => {
                                return Err(format!(
                                    "`{walked}` is a {}, not a table",
                                    other.type_str()
                                ))
                            }
                        },
                    };
                    if last {
                        t.insert(key.clone(), value);
                        return Ok(());
                    }
                    let next_is_index = matches!(self.segments[k + 1], Segment::Index(_));
                    if next_is_index && !t.contains_key(key) {
                        return Err(format!(
                            "`{}` is not in the base config (an index needs an existing array)",
                            self.walked(k + 1)
                        ));
                    }
                    current = t
                        .entry(key.clone())
                        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                }
                Segment::Index(i) => {
                    let array = match current {
                        toml::Value::Array(a) => a,
                        other => {
                            return Err(format!(
                                "`{walked}` is a {}, not an array",
                                other.type_str()
                            ))
                        }
                    };
                    let len = array.len();
                    let slot = array.get_mut(*i).ok_or_else(|| {
                        format!("`{walked}` has {len} entries in the base config, no [{i}]")
                    })?;
                    if last {
                        *slot = value;
                        return Ok(());
                    }
                    current = slot;
                }
            }
        }
        Err("empty path".into())
    }

    fn walked(&self, upto: usize) -> String {
        let mut s = String::new();
        for seg in &self.segments[..upto] {
            match seg {
                Segment::Key(k) => {
                    if !s.is_empty() {
                        s.push('.');
                    }
                    s.push_str(k);
                }
                Segment::Index(i) => s.push_str(&format!("[{i}]")),
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_sets_nested_paths() {
        let mut t: toml::Table =
            toml::from_str("[bubble]\nmass_kg = 1.0\n[[damping]]\nkind = \"modal\"\nzeta = 0.01\n")
                .unwrap();
        let p = ConfigPath::parse("parameter[0].path", "damping[0].zeta").unwrap();
        assert_eq!(
            p.segments,
            vec![
                Segment::Key("damping".into()),
                Segment::Index(0),
                Segment::Key("zeta".into())
            ]
        );
        p.set(&mut t, toml::Value::Float(0.02)).unwrap();
        assert_eq!(t["damping"][0]["zeta"].as_float(), Some(0.02));
        ConfigPath::parse("f", "hydro.drag.model")
            .unwrap()
            .set(&mut t, toml::Value::String("off".into()))
            .unwrap();
        assert_eq!(t["hydro"]["drag"]["model"].as_str(), Some("off"));
        let e = ConfigPath::parse("f", "damping[3].zeta")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.1))
            .unwrap_err();
        assert!(e.contains("has 1 entries"), "{e}");
        let e = ConfigPath::parse("f", "bubble.mass_kg.x")
            .unwrap()
            .set(&mut t, toml::Value::Float(0.1))
            .unwrap_err();
        assert!(e.contains("`bubble.mass_kg` is a float"), "{e}");
        assert!(ConfigPath::parse("f", "a..b").is_err());
        assert!(ConfigPath::parse("f", "a[x]").is_err());
        assert!(ConfigPath::parse("f", "a[1").is_err());
    }
}

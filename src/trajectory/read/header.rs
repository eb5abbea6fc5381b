//! The comment line of an extended XYZ frame: `key=value` pairs (values in double quotes may
//! hold spaces), the container from `Lattice`, `Origin` and `pbc`, our frame keys, and the
//! atom columns from `Properties`.

/// Where the numbers a frame needs are in an atom line.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// Columns of a line in all.
    pub count: usize,
    /// Column of x (y follows).
    pub pos: usize,
    /// Column of the radius.
    pub radius: usize,
    /// Column of vx (vy follows).
    pub velo: usize,
    /// Column of the spin about z (the last of `omega`).
    pub omega: usize,
    /// Column of the id, if the file has one.
    pub id: Option<usize>,
}

/// What a comment line says about its frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// `Time`, in s.
    pub time: f64,
    /// `frame`, `phase` and `phase_pi`.
    pub frame: u64,
    /// The phase bin.
    pub phase: usize,
    /// The phase in units of π.
    pub phase_pi: f64,
    /// `plate_height` (m) and `plate_velocity` (m/s).
    pub plate: (f64, f64),
    /// Width and height of the container (`Lattice`), in m.
    pub size: (f64, f64),
    /// y of the container's bottom (`Origin`), in m; 0 if not given.
    pub origin_y: f64,
    /// The first two `pbc` flags (false if not given).
    pub periodic: [bool; 2],
    /// The atom columns.
    pub columns: Columns,
}

/// Splits a comment line into `(key, value)` pairs; a key alone has the value `T`.
pub fn pairs(text: &str) -> Result<Vec<(&str, String)>, String> {
    let mut out = Vec::new();
    let mut rest = text.trim_start();
    while !rest.is_empty() {
        let end = rest.find(|c: char| c == '=' || c.is_ascii_whitespace()).unwrap_or(rest.len());
        let key = &rest[..end];
        if key.is_empty() {
            return Err("a `=` without a key".into());
        }
        rest = &rest[end..];
        let value = match rest.strip_prefix('=') {
            None => "T".to_string(),
            Some(after) => {
                let (value, after) = value(after).map_err(|e| format!("key `{key}`: {e}"))?;
                rest = after;
                value
            }
        };
        out.push((key, value));
        rest = rest.trim_start();
    }
    Ok(out)
}

/// One value and the text after it: quoted (with `\"` and `\\` escapes) or up to a space.
fn value(text: &str) -> Result<(String, &str), String> {
    let Some(quoted) = text.strip_prefix('"') else {
        let end = text.find(|c: char| c.is_ascii_whitespace()).unwrap_or(text.len());
        return Ok((text[..end].to_string(), &text[end..]));
    };
    let mut value = String::new();
    let mut chars = quoted.char_indices();
    while let Some((k, c)) = chars.next() {
        match c {
            '"' => return Ok((value, &quoted[k + 1..])),
            '\\' => value.push(chars.next().map_or('\\', |(_, c)| c)),
            c => value.push(c),
        }
    }
    Err("a quoted value without its closing `\"`".into())
}

/// A finite number.
pub fn number(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("bad number `{text}`")),
    }
}

/// `N` finite numbers separated by spaces, the value of `key`.
fn numbers<const N: usize>(key: &str, text: &str) -> Result<[f64; N], String> {
    let values = text.split_ascii_whitespace().map(number).collect::<Result<Vec<_>, _>>();
    let values = values.map_err(|e| format!("{key}: {e}"))?;
    values.try_into().map_err(|v: Vec<f64>| format!("{key}: expected {N} numbers, found {}", v.len()))
}

/// A `pbc` flag: T or F (True, False).
fn flag(text: &str) -> Result<bool, String> {
    match text.to_ascii_uppercase().as_str() {
        "T" | "TRUE" => Ok(true),
        "F" | "FALSE" => Ok(false),
        _ => Err(format!("pbc: expected T or F, found `{text}`")),
    }
}

/// A whole number, the value of `key`.
fn integer<T: std::str::FromStr>(key: &str, text: &str) -> Result<T, String> {
    text.parse().map_err(|_| format!("{key}: expected a whole number, found `{text}`"))
}

/// Reads a comment line. `Lattice`, `Properties`, `Time`, `frame`, `phase`, `phase_pi`,
/// `plate_height` and `plate_velocity` are required; `Origin` and `pbc` optional; others ignored.
pub fn parse(text: &str) -> Result<Header, String> {
    let mut size = None;
    let mut columns = None;
    let (mut time, mut frame, mut phase, mut phase_pi, mut height, mut velocity) = (None, None, None, None, None, None);
    let (mut origin_y, mut periodic) = (0.0, [false; 2]);
    for (key, value) in pairs(text)? {
        match key.to_ascii_lowercase().as_str() {
            "lattice" => {
                let v: [f64; 9] = numbers(key, &value)?;
                if !(v[0] > 0.0 && v[4] > 0.0) {
                    return Err(format!("Lattice: the width and height must be positive, not {} and {}", v[0], v[4]));
                }
                size = Some((v[0], v[4]));
            }
            "origin" => origin_y = numbers::<3>(key, &value)?[1],
            "pbc" => {
                let flags: Vec<&str> = value.split_ascii_whitespace().collect();
                let [x, y, _] = flags[..] else { return Err(format!("pbc: expected 3 flags, found `{value}`")) };
                periodic = [flag(x)?, flag(y)?];
            }
            "properties" => columns = Some(properties(&value).map_err(|e| format!("Properties: {e}"))?),
            "time" => time = Some(number(&value).map_err(|e| format!("Time: {e}"))?),
            "frame" => frame = Some(integer(key, &value)?),
            "phase" => phase = Some(integer(key, &value)?),
            "phase_pi" => phase_pi = Some(number(&value).map_err(|e| format!("phase_pi: {e}"))?),
            "plate_height" => height = Some(number(&value).map_err(|e| format!("plate_height: {e}"))?),
            "plate_velocity" => velocity = Some(number(&value).map_err(|e| format!("plate_velocity: {e}"))?),
            _ => {}
        }
    }
    let missing = |key: &str| format!("the comment line has no {key}=");
    Ok(Header {
        time: time.ok_or_else(|| missing("Time"))?,
        frame: frame.ok_or_else(|| missing("frame"))?,
        phase: phase.ok_or_else(|| missing("phase"))?,
        phase_pi: phase_pi.ok_or_else(|| missing("phase_pi"))?,
        plate: (height.ok_or_else(|| missing("plate_height"))?, velocity.ok_or_else(|| missing("plate_velocity"))?),
        size: size.ok_or_else(|| missing("Lattice"))?,
        origin_y,
        periodic,
        columns: columns.ok_or_else(|| missing("Properties"))?,
    })
}

/// Most columns an atom line may have.
const MAX_COLUMNS: usize = 1000;

/// The columns of `name:type:count` triples; `pos` and `velo` need 2 or 3 reals, `omega` 1 or 3,
/// `radius` 1, `id` (optional) 1 integer.
pub fn properties(text: &str) -> Result<Columns, String> {
    let parts: Vec<&str> = text.split(':').collect();
    if !parts.len().is_multiple_of(3) {
        return Err(format!("expected name:type:count triples, found `{text}`"));
    }
    let (mut count, mut found) = (0, Vec::new());
    for triple in parts.chunks(3) {
        let (name, kind) = (triple[0], triple[1]);
        let n: usize =
            triple[2].parse().ok().filter(|&n| n > 0).ok_or(format!("`{name}`: bad count `{}`", triple[2]))?;
        if !matches!(kind, "S" | "R" | "I" | "L") {
            return Err(format!("`{name}`: unknown type `{kind}`"));
        }
        found.push((name, kind, n, count));
        count += n;
        if count > MAX_COLUMNS {
            return Err(format!("more than {MAX_COLUMNS} columns"));
        }
    }
    let column = |name: &str, kind: &str, counts: &[usize]| -> Result<Option<(usize, usize)>, String> {
        match found.iter().find(|f| f.0 == name) {
            None => Ok(None),
            Some(&(_, k, n, at)) if k == kind && counts.contains(&n) => Ok(Some((at, n))),
            Some(&(_, k, n, _)) => Err(format!("`{name}` is {k}:{n}, expected {kind} with a count of {counts:?}")),
        }
    };
    let required = |name: &str, kind: &str, counts: &[usize]| {
        column(name, kind, counts)?.ok_or_else(|| format!("no `{name}` column"))
    };
    let (omega, n) = required("omega", "R", &[1, 3])?;
    Ok(Columns {
        count,
        pos: required("pos", "R", &[2, 3])?.0,
        radius: required("radius", "R", &[1])?.0,
        velo: required("velo", "R", &[2, 3])?.0,
        omega: omega + n - 1,
        id: column("id", "I", &[1])?.map(|c| c.0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_values_keep_their_spaces() {
        let p = pairs(r#"a=1 b="x y  z" c flag="q\"uote" d="""#).unwrap();
        let p: Vec<(&str, &str)> = p.iter().map(|(k, v)| (*k, v.as_str())).collect();
        assert_eq!(p, [("a", "1"), ("b", "x y  z"), ("c", "T"), ("flag", "q\"uote"), ("d", "")]);
        assert!(pairs(r#"a="open"#).unwrap_err().contains("closing"));
        assert!(pairs("=3").is_err());
    }

    #[test]
    fn properties_give_the_columns() {
        let ours = properties("species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:id:I:1").unwrap();
        assert_eq!(ours, Columns { count: 12, pos: 1, radius: 4, velo: 5, omega: 10, id: Some(11) });
        let other = properties("omega:R:1:velo:R:2:pos:R:2:radius:R:1").unwrap();
        assert_eq!(other, Columns { count: 6, pos: 3, radius: 5, velo: 1, omega: 0, id: None });
        assert!(properties("pos:R:3:radius:R:1:velo:R:3").unwrap_err().contains("omega"));
        assert!(properties("pos:R:3:radius:I:1:velo:R:3:omega:R:3").unwrap_err().contains("radius"));
        assert!(properties("pos:R").is_err());
        assert!(properties("pos:R:x").is_err());
        assert!(properties("pos:Q:3").is_err());
    }
}

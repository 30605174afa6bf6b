//! Reading CalculiX `.dat` result files (the `*NODE PRINT` tables and the
//! `*CONTACT PRINT` contact-force statistics).

use super::inp::Mesh2d;
use crate::error::{Error, Result};

/// One table of a CalculiX `.dat` file: a nodal quantity for a node set at
/// one time (the end of a step for a static analysis).
#[derive(Debug, Clone, PartialEq)]
pub struct DatTable {
    /// The quantity as CalculiX names it (`forces`, `displacements`, ...).
    pub quantity: String,
    /// The node set (upper case).
    pub set: String,
    /// Step time (1 at the end of the first static step, 2 of the second, ...).
    pub time: f64,
    /// Node number and its three components.
    pub rows: Vec<(u64, [f64; 3])>,
}

impl DatTable {
    /// Sum of the components over the rows.
    pub fn total(&self) -> [f64; 3] {
        self.rows.iter().fold([0.0; 3], |a, (_, v)| {
            [a[0] + v[0], a[1] + v[1], a[2] + v[2]]
        })
    }

    /// Moment about the z axis through `centre` of the nodal forces of this
    /// table: `M = sum (x - x_c) F_y - (y - y_c) F_x` [N m] (a reaction table
    /// gives the torque the constrained nodes exert on the structure).
    ///
    /// # Errors
    /// [`Error::Numerical`] when a node is not in `mesh`.
    pub fn moment_about(&self, mesh: &Mesh2d, centre: [f64; 2]) -> Result<f64> {
        let mut m = 0.0;
        for (n, f) in &self.rows {
            let [x, y] = mesh.node(*n).ok_or_else(|| {
                Error::Numerical(format!(
                    "node {n} of the CalculiX results is not in the mesh"
                ))
            })?;
            m += (x - centre[0]) * f[1] - (y - centre[1]) * f[0];
        }
        Ok(m)
    }
}

/// Parses the text of a CalculiX `.dat` file: each table starts with a
/// header line `<quantity> (<components>) for set <NAME> and time <t>`
/// followed by rows `node v1 v2 v3`.
///
/// # Errors
/// [`Error::Numerical`] when a header has no set name or time, or a row
/// does not parse.
pub fn parse_dat(text: &str) -> Result<Vec<DatTable>> {
    let mut tables: Vec<DatTable> = Vec::new();
    let mut open = false;
    for (i, raw) in text.lines().enumerate() {
        let s = raw.trim();
        if s.is_empty() {
            continue;
        }
        if let Some(pos) = s.find(" for set ") {
            let quantity = s[..pos].split('(').next().unwrap_or("").trim().to_string();
            let rest = &s[pos + " for set ".len()..];
            let (set, time) = rest.split_once(" and time ").ok_or_else(|| {
                Error::Numerical(format!("CalculiX .dat line {}: no time in `{s}`", i + 1))
            })?;
            let time: f64 = time.trim().parse().map_err(|_| {
                Error::Numerical(format!("CalculiX .dat line {}: bad time in `{s}`", i + 1))
            })?;
            tables.push(DatTable {
                quantity,
                set: set.trim().to_string(),
                time,
                rows: Vec::new(),
            });
            open = true;
            continue;
        }
        let f: Vec<&str> = s.split_whitespace().collect();
        let row = (f.len() == 4)
            .then(|| {
                let n = f[0].parse::<u64>().ok()?;
                let v: Vec<f64> = f[1..]
                    .iter()
                    .map(|x| x.parse::<f64>().ok())
                    .collect::<Option<_>>()?;
                Some((n, [v[0], v[1], v[2]]))
            })
            .flatten();
        match (row, open, tables.last_mut()) {
            (Some(r), true, Some(t)) => t.rows.push(r),
            // Lines outside tables (headers of other outputs) end a table.
            _ => open = false,
        }
    }
    Ok(tables)
}

/// The table of `quantity` for `set` at step time `time` (within 1e-9).
pub fn find_table<'a>(
    tables: &'a [DatTable],
    quantity: &str,
    set: &str,
    time: f64,
) -> Option<&'a DatTable> {
    tables.iter().find(|t| {
        t.quantity == quantity && t.set.eq_ignore_ascii_case(set) && (t.time - time).abs() < 1e-9
    })
}

/// The total contact force of one contact pair at one time, from
/// `*CONTACT PRINT, SLAVE=s, MASTER=m` with `CF` (CalculiX 2.20 manual,
/// `*CONTACT PRINT`): the force of the contact pressure on the slave
/// surface, integrated over its contact elements, and its moment about the
/// origin. For a frictionless pair it is the whole force the two surfaces
/// exchange, so it measures a tooth pair's load directly (not through the
/// stresses of the elements next to the flank).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Index `i` of the pair's surfaces `S<i>` / `M<i>` (the decks' names).
    pub pair: usize,
    /// Step time (1 at the end of the first static step, 2 of the second, ...).
    pub time: f64,
    /// Total force on the slave surface `(F_x, F_y, F_z)` \[N\].
    pub force: [f64; 3],
    /// Its moment about the origin `(M_x, M_y, M_z)` \[N m\].
    pub moment: [f64; 3],
}

/// Parses the contact-force statistics of a CalculiX `.dat` file: each block
/// starts `statistics for slave set S<i>, master set M<i> and time <t>`,
/// and the first line of numbers after it holds the total force and its
/// moment about the origin (six numbers). Blocks of other surface names are
/// skipped.
///
/// # Errors
/// [`Error::Numerical`] when a block has no time or its force line does not
/// hold six numbers.
pub fn parse_contact_forces(text: &str) -> Result<Vec<ContactForce>> {
    const HEAD: &str = "statistics for slave set ";
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    let mut out = Vec::new();
    for (i, s) in lines.iter().enumerate() {
        let Some(rest) = s.strip_prefix(HEAD) else {
            continue;
        };
        let bad =
            |what: &str| Error::Numerical(format!("CalculiX .dat line {}: {what} in `{s}`", i + 1));
        let (sets, time) = rest
            .split_once(" and time ")
            .ok_or_else(|| bad("no time"))?;
        let time: f64 = time.trim().parse().map_err(|_| bad("bad time"))?;
        let (slave, master) = sets
            .split_once(", master set ")
            .ok_or_else(|| bad("no master set"))?;
        let index = |name: &str, prefix: char| {
            name.trim()
                .strip_prefix(prefix)
                .and_then(|n| n.parse::<usize>().ok())
        };
        let (Some(pair), Some(m)) = (index(slave, 'S'), index(master, 'M')) else {
            continue;
        };
        if pair != m {
            continue;
        }
        // The first line after the header that starts with a number, within
        // this block (before the next block's header).
        let numbers = lines[i + 1..]
            .iter()
            .take_while(|l| !l.starts_with(HEAD))
            .find(|l| {
                l.split_whitespace()
                    .next()
                    .is_some_and(|w| w.parse::<f64>().is_ok())
            })
            .ok_or_else(|| bad("no force line"))?;
        let v: Vec<f64> = numbers
            .split_whitespace()
            .map(str::parse)
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad("bad force line"))?;
        if v.len() != 6 {
            return Err(bad("a force line without six numbers"));
        }
        out.push(ContactForce {
            pair,
            time,
            force: [v[0], v[1], v[2]],
            moment: [v[3], v[4], v[5]],
        });
    }
    Ok(out)
}

/// The contact force of pair `pair` at step time `time` (within 1e-9).
pub fn find_contact_force(
    forces: &[ContactForce],
    pair: usize,
    time: f64,
) -> Option<&ContactForce> {
    forces
        .iter()
        .find(|f| f.pair == pair && (f.time - time).abs() < 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_tables_and_moments() {
        let text = "\n forces (fx,fy,fz) for set NHUB and time  0.1000000E+01\n\n         2  1.0E+00 -2.0E+00  0.0E+00\n         3 -1.0E+00  4.0E+00  0.0E+00\n\n forces (fx,fy,fz) for set NHUB and time  0.2000000E+01\n\n         2  2.0E+00  0.0E+00  0.0E+00\n";
        let t = parse_dat(text).unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].rows.len(), 2);
        assert_eq!(t[0].total(), [0.0, 2.0, 0.0]);
        let mesh = Mesh2d::parse("*NODE\n2, 1, 0\n3, 0, 1\n").unwrap();
        // Node 2 at (1,0): M = 1*(-2) - 0 = -2; node 3 at (0,1): M = 0 - 1*(-1) = 1.
        assert_eq!(t[0].moment_about(&mesh, [0.0, 0.0]).unwrap(), -1.0);
        assert!(find_table(&t, "forces", "nhub", 2.0).is_some());
    }

    /// The block CalculiX 2.20 writes for `*CONTACT PRINT` / `CF` (an open
    /// pair prints zeros and NaN), between node tables that still parse.
    #[test]
    fn parses_contact_force_statistics() {
        let text = " statistics for slave set S0, master set M0 and time  0.1000000E+01\n\n   total surface force (fx,fy,fz) and moment about the origin (mx,my,mz)\n\n    0.000000E+00  0.000000E+00  0.000000E+00  0.000000E+00  0.000000E+00  0.000000E+00\n\n   center of gravity and mean normal\n\n             NaN           NaN           NaN           NaN           NaN           NaN\n\n statistics for slave set S1, master set M1 and time  0.2000000E+01\n\n   total surface force (fx,fy,fz) and moment about the origin (mx,my,mz)\n\n    6.668401E+03 -3.460778E+03 -1.193945E-13  2.005456E-06  3.879112E-06 -7.202963E+02\n\n   center of gravity and mean normal\n\n    5.503244E-03  1.051600E-01  2.098645E-16 -8.875852E-01  4.606427E-01  1.387576E-17\n\n forces (fx,fy,fz) for set NHUB and time  0.2000000E+01\n\n         2  2.0E+00  0.0E+00  0.0E+00\n";
        let f = parse_contact_forces(text).unwrap();
        assert_eq!(f.len(), 2);
        assert_eq!((f[0].pair, f[0].time, f[0].force), (0, 1.0, [0.0; 3]));
        let one = find_contact_force(&f, 1, 2.0).unwrap();
        assert_eq!(one.force[0], 6.668401e3);
        assert_eq!(one.moment[2], -7.202963e2);
        assert!(find_contact_force(&f, 1, 1.0).is_none());
        let t = parse_dat(text).unwrap();
        assert_eq!(t.len(), 1);
        assert_eq!(t[0].rows, vec![(2, [2.0, 0.0, 0.0])]);
        let broken = text.replace("-7.202963E+02", "");
        assert!(parse_contact_forces(&broken).is_err());
        // A block without its numbers does not borrow the next block's.
        let cut = " statistics for slave set S0, master set M0 and time  0.1000000E+01\n\n   total surface force (fx,fy,fz) and moment about the origin (mx,my,mz)\n\n statistics for slave set S1, master set M1 and time  0.1000000E+01\n\n    1.0E+00  2.0E+00  0.0E+00  0.0E+00  0.0E+00  3.0E+00\n";
        assert!(parse_contact_forces(cut).is_err());
    }
}

//! Colours, line styles and sizes shared by the charts, and the one mechanism → colour table.

use plotters::style::RGBColor;

/// Series colours in order (the Tableau 10 palette: distinct, and readable in grey scale and
/// by most colour-blind readers).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x17, 0xbe, 0xcf),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
];

/// The colour of series number `index`.
pub fn colour(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// The one colour of each damping mechanism, the same in every figure: matched by the first
/// keyword of the table that the mechanism's `model/component` name contains.
const MECHANISMS: [(&str, RGBColor); 17] = [
    ("modal_subsystem", RGBColor(0xc5, 0xb0, 0xd5)),
    ("modal", RGBColor(0x1f, 0x77, 0xb4)),
    ("rayleigh_damping/mass", RGBColor(0x9e, 0xda, 0xe5)),
    ("rayleigh_damping/stiffness", RGBColor(0x17, 0xbe, 0xcf)),
    ("rayleigh", RGBColor(0x17, 0xbe, 0xcf)),
    ("stiffness_damping", RGBColor(0x94, 0x67, 0xbd)),
    ("stiffness_proportional", RGBColor(0x94, 0x67, 0xbd)),
    ("hysteretic", RGBColor(0x8c, 0x56, 0x4b)),
    ("coulomb", RGBColor(0xd6, 0x27, 0x28)),
    ("drag", RGBColor(0x2c, 0xa0, 0x2c)),
    ("radiation", RGBColor(0xbc, 0xbd, 0x22)),
    ("axial_friction", RGBColor(0x98, 0xdf, 0x8a)),
    ("absorber", RGBColor(0xff, 0x7f, 0x0e)),
    ("sprung", RGBColor(0xff, 0xbb, 0x78)),
    ("slosh", RGBColor(0xe3, 0x77, 0xc2)),
    ("tank", RGBColor(0xe3, 0x77, 0xc2)),
    ("hull", RGBColor(0x7f, 0x7f, 0x7f)),
];

/// Colours for mechanisms outside the table, picked by a hash of the name (stable across
/// figures and runs).
const OTHER: [RGBColor; 6] = [
    RGBColor(0x39, 0x3b, 0x79),
    RGBColor(0x63, 0x79, 0x39),
    RGBColor(0x8c, 0x6d, 0x31),
    RGBColor(0x84, 0x3c, 0x39),
    RGBColor(0x7b, 0x41, 0x73),
    RGBColor(0x52, 0x54, 0xa3),
];

/// The colour of a damping mechanism (`modal_damping/viscous`, `hydro/drag`, …): the same in
/// every figure of every study.
pub fn mechanism_colour(name: &str) -> RGBColor {
    if let Some((_, c)) = MECHANISMS.iter().find(|(k, _)| name.contains(k)) {
        return *c;
    }
    // FNV-1a: stable, unlike the std hasher
    let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    OTHER[(hash % OTHER.len() as u64) as usize]
}

/// The colours of a set of mechanisms (every mechanism of a study's figures): the table's
/// colour for each mechanism it knows, and for the others distinct colours not yet taken, in
/// name order — so within one study every mechanism has its own colour, the same in every
/// figure.
#[derive(Debug, Clone, Default)]
pub struct MechanismColours {
    assigned: Vec<(String, RGBColor)>,
}

impl MechanismColours {
    /// Colours for `names` (duplicates ignored).
    pub fn new<'a>(names: impl IntoIterator<Item = &'a str>) -> Self {
        let mut names: Vec<&str> = names.into_iter().collect();
        names.sort_unstable();
        names.dedup();
        let mut assigned: Vec<(String, RGBColor)> = Vec::new();
        let mut unknown = Vec::new();
        for name in names {
            match MECHANISMS.iter().find(|(k, _)| name.contains(k)) {
                Some((_, c)) if !assigned.iter().any(|(_, a)| a == c) => {
                    assigned.push((name.to_string(), *c))
                }
                _ => unknown.push(name),
            }
        }
        let pool = OTHER
            .iter()
            .chain(MECHANISMS.iter().map(|(_, c)| c))
            .chain(PALETTE.iter());
        let mut free = pool
            .filter(|c| !assigned.iter().any(|(_, a)| a == *c))
            .copied()
            .collect::<Vec<_>>();
        free.dedup();
        for (k, name) in unknown.into_iter().enumerate() {
            let colour = free.get(k).copied().unwrap_or_else(|| colour(k));
            assigned.push((name.to_string(), colour));
        }
        Self { assigned }
    }

    /// The colour of `name` (the fixed table's, if it was not in the set).
    pub fn get(&self, name: &str) -> RGBColor {
        self.assigned
            .iter()
            .find(|(n, _)| n == name)
            .map_or_else(|| mechanism_colour(name), |(_, c)| *c)
    }
}

/// Text colour.
pub const TEXT: RGBColor = RGBColor(0x20, 0x20, 0x20);
/// Grid colour.
pub const GRID: RGBColor = RGBColor(0xe4, 0xe4, 0xe4);
/// Marker line colour.
pub const MARKER: RGBColor = RGBColor(0x70, 0x70, 0x70);

/// The font family name (the embedded DejaVu Sans, see [`super::font`]).
pub const FONT: &str = "sans-serif";
/// Title font size, px.
pub const TITLE_SIZE: f64 = 18.0;
/// Axis label font size, px.
pub const LABEL_SIZE: f64 = 15.0;
/// Tick label font size, px.
pub const TICK_SIZE: f64 = 13.0;
/// Legend font size, px.
pub const LEGEND_SIZE: f64 = 13.0;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// A solid line (the default).
    #[default]
    Solid,
    /// A dashed line.
    Dashed,
    /// A dotted line.
    Dotted,
}

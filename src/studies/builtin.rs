//! The paper's studies (Zhao et al. 2024, Figs. 11 and 12) as grids, and the regimes read from a
//! study: contact loss begins at the critical speed; below it the impact is subcritical (governed by
//! the track's stiffness), above it transcritical (governed by the wheel's and rail's inertia).

use super::grid::{Grid, Value, Variable};
use serde::Serialize;

/// The built-in studies: name, what it is, its `--vary` specs.
pub const BUILTIN: [(&str, &str, [&str; 2]); 2] = [
    (
        "p1-speed",
        "Fig. 11: P1 against speed (10–400 km/h) for the new, edge-worn and completely worn flats and \
         the haversine flat of the same depth (run it at --depth-mm 0.2, 0.4 and 0.6)",
        ["model=new,edge-worn,completely-worn,haversine", "speed-kmh=10:400:10"],
    ),
    (
        "speed-gamma",
        "Fig. 12: the speed × γ map, 41 speeds (10–410 km/h) × 21 γ across the feasible band at the \
         flat's β (--beta, default the preset's), with its cuts at fixed speed and fixed γ",
        ["speed-kmh=10:410:10", "gamma-frac=0:1:0.05"],
    ),
];

/// The `--vary` specs of the built-in study `name`.
pub fn axes(name: &str) -> Result<Vec<String>, String> {
    BUILTIN
        .iter()
        .find(|b| b.0 == name)
        .map(|b| b.2.iter().map(|s| s.to_string()).collect())
        .ok_or_else(|| {
            let names: Vec<&str> = BUILTIN.iter().map(|b| b.0).collect();
            format!("unknown built-in study '{name}': use {}", names.join(" or "))
        })
}

/// Where contact loss begins along speed on one curve of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Onset {
    /// The curve: the other axis's value (`gamma_frac=0.5`), or `all` in a 1-D study.
    pub curve: String,
    /// The lowest speed of the grid with contact loss, km/h; None when no point loses contact.
    pub speed_kmh: Option<f64>,
}

/// The onset of contact loss on every curve along the speed axis of `grid`, from each point's
/// contact-loss duration (None for a failed point). Empty without a speed axis.
pub fn onsets(grid: &Grid, contact_loss: &[(usize, Option<f64>)]) -> Vec<Onset> {
    let Some(speed_axis) = grid.axes.iter().position(|a| a.variable == Variable::SpeedKmh) else {
        return Vec::new();
    };
    let other = (grid.axes.len() == 2).then(|| 1 - speed_axis);
    let curves: Vec<Option<&Value>> = match other {
        Some(o) => grid.axes[o].values.iter().map(Some).collect(),
        None => vec![None],
    };
    curves
        .into_iter()
        .map(|curve| {
            let speed_kmh = contact_loss
                .iter()
                .filter(|(_, loss)| loss.is_some_and(|l| l > 0.0))
                .map(|&(index, _)| grid.point(index))
                .filter(|p| other.is_none_or(|o| Some(&p.values[o]) == curve))
                .filter_map(|p| p.values[speed_axis].number())
                .fold(None, |low: Option<f64>, v| Some(low.map_or(v, |l| l.min(v))));
            Onset {
                curve: match (other, curve) {
                    (Some(o), Some(v)) => format!("{}={v}", grid.axes[o].variable.column()),
                    _ => "all".to_string(),
                },
                speed_kmh,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::Axis;

    #[test]
    fn builtins_parse_to_the_paper_grids() {
        let map = Grid::new(
            axes("speed-gamma")
                .unwrap()
                .iter()
                .map(|s| Axis::parse(s).unwrap())
                .collect(),
        )
        .unwrap();
        assert_eq!(map.len(), 41 * 21);
        let fig11 = Grid::new(
            axes("p1-speed")
                .unwrap()
                .iter()
                .map(|s| Axis::parse(s).unwrap())
                .collect(),
        )
        .unwrap();
        assert_eq!(fig11.len(), 4 * 40);
        assert!(axes("fig13").unwrap_err().contains("p1-speed or speed-gamma"));
    }

    #[test]
    fn onset_is_the_lowest_speed_with_contact_loss_per_curve() {
        let grid = Grid::new(vec![
            Axis::parse("speed-kmh=50,100,150").unwrap(),
            Axis::parse("beta=1,2").unwrap(),
        ])
        .unwrap();
        // index = i_speed·2 + i_beta; β = 1 loses contact from 100 km/h, β = 2 never.
        let loss = [
            (0, Some(0.0)),
            (2, Some(0.3)),
            (4, Some(0.5)),
            (1, Some(0.0)),
            (3, None),
            (5, Some(0.0)),
        ];
        let o = onsets(&grid, &loss);
        assert_eq!(
            o[0],
            Onset {
                curve: "beta=1".into(),
                speed_kmh: Some(100.0)
            }
        );
        assert_eq!(
            o[1],
            Onset {
                curve: "beta=2".into(),
                speed_kmh: None
            }
        );
    }
}

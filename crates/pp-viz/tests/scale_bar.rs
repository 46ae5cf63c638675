//! The scale bar's length: always 1, 2 or 5 × 10^k metres and 10-25% of the map width, for
//! map widths from 1 cm to 10 km; the label names that length.

use pp_viz::ScaleBar;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
}

/// Metres named by a label such as "50 cm".
fn parse_label(label: &str) -> f64 {
    let (number, unit) = label.split_once(' ').expect("number and unit");
    let factor = match unit {
        "km" => 1e3,
        "m" => 1.0,
        "cm" => 1e-2,
        "mm" => 1e-3,
        "µm" => 1e-6,
        other => panic!("unit {other:?}"),
    };
    number.parse::<f64>().expect("number") * factor
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn bar_is_round_and_a_tenth_to_a_quarter_of_the_width(log_width in -2.0f64..=4.0) {
        let width = 10f64.powf(log_width);
        let bar = ScaleBar::for_width(width).unwrap();
        prop_assert!([1, 2, 5].contains(&bar.mantissa), "{:?}", bar);
        let expected = f64::from(bar.mantissa) * 10f64.powi(bar.exponent);
        prop_assert!((bar.metres - expected).abs() <= expected * 1e-12, "{:?}", bar);
        let fraction = bar.metres / width;
        prop_assert!((0.1 - 1e-9..=0.25 + 1e-9).contains(&fraction), "{} m of {} m: {}", bar.metres, width, fraction);
        // The next larger round length would exceed a quarter of the width.
        let next = match bar.mantissa { 1 => 2.0, 2 => 5.0, _ => 10.0 } * 10f64.powi(bar.exponent);
        prop_assert!(next > width * 0.25 * (1.0 - 1e-9));
        let named = parse_label(&bar.label());
        prop_assert!((named - bar.metres).abs() <= bar.metres * 1e-9, "{} vs {}", bar.label(), bar.metres);
        prop_assert!(!bar.label().contains('.'), "{}", bar.label());
    }
}

#[test]
fn labels_of_typical_maps() {
    let label = |w: f64| ScaleBar::for_width(w).unwrap().label();
    assert_eq!(label(19.2), "2 m"); // TurtleBot3 world: 384 cells of 5 cm
    assert_eq!(label(3.0), "50 cm");
    assert_eq!(label(0.05), "1 cm");
    assert_eq!(label(1000.0), "200 m");
    assert_eq!(label(10_000.0), "2 km");
    assert!(ScaleBar::for_width(f64::NAN).is_err());
}

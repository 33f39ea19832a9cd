use super::*;

const CSV: &str = "time,rotor.x,contact.N\n0,0,0\n0.1,1e-4,5\n# comment\n0.2,-1e-4,0\n";

#[test]
fn reads_columns_by_header() {
    let s = Series::from_csv(CSV).unwrap();
    assert_eq!(s.time, [0.0, 0.1, 0.2]);
    assert_eq!(
        s.columns[0],
        ("rotor.x".to_string(), vec![0.0, 1e-4, -1e-4])
    );
    assert_eq!(s.columns[1].1, [0.0, 5.0, 0.0]);
}

#[test]
fn rejects_ragged_or_short_files() {
    assert!(Series::from_csv("time,a\n0,1\n1\n")
        .unwrap_err()
        .contains("line 3"));
    assert!(Series::from_csv("time,a\n0,1\n").is_err());
    assert!(Series::from_csv("time\n0\n1\n").is_err());
    assert!(Series::from_csv("time,a\n0,x\n1,2\n").is_err());
}

#[test]
fn one_polyline_per_column_spanning_the_plot_width() {
    let svg = svg(&Series::from_csv(CSV).unwrap());
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert_eq!(svg.matches("<polyline").count(), 2);
    assert!(svg.contains(">rotor.x</text>") && svg.contains(">contact.N</text>"));
    // first point at the left edge (t = 0), last at the right edge (t = 0.2)
    let first = svg.split("points=\"").nth(1).unwrap();
    assert!(first.starts_with(&format!("{LEFT:.1},")), "{first}");
    let points = first.split('"').next().unwrap();
    assert!(points.ends_with(&format!("{:.1},{:.1}", WIDTH - RIGHT, TOP + PANEL_HEIGHT)));
}

#[test]
fn dense_series_are_reduced_to_an_envelope_per_pixel() {
    let n = 100_000;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let values: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let s = Series {
        time,
        columns: vec![("square".to_string(), values)],
    };
    let svg = svg(&s);
    let points = svg
        .split("points=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let count = points.split(' ').count();
    assert!(count <= 2 * (WIDTH as usize + 1), "{count} points");
    // the envelope keeps both extremes
    let ys: Vec<f64> = points
        .split(' ')
        .map(|p| p.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(ys.contains(&TOP) && ys.contains(&(TOP + PANEL_HEIGHT)));
}

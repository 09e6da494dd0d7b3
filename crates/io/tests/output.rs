//! Round trips of the output writers: VTK arrays read back exactly (vtkio's reader),
//! pvd lists files and times, CSV header and rows parse back.

use std::path::PathBuf;

use sluice_io::output::{
    CsvSeries, FieldData, OutputError, ParticleData, PvdCollection, VtkSeries, read_csv,
    write_fields_vti, write_particles_vtp,
};
use sluice_mesh::Grid;
use vtkio::model::{Attribute, DataSet, Piece, Vtk};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-io-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read(path: &std::path::Path) -> Vtk {
    Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()))
}

fn array(attrs: &[Attribute], name: &str) -> Vec<f64> {
    for a in attrs {
        if let Attribute::DataArray(d) = a {
            if d.name == name {
                return d.data.cast_into::<f64>().unwrap();
            }
        }
    }
    panic!("no array {name}");
}

#[test]
fn fields_round_trip_exactly_plain_and_compressed() {
    let dir = temp_dir("vti");
    let grid = Grid::from_extent([0.0, 0.0, 0.0], [0.3, 0.015, 0.6], [6, 1, 4]).unwrap();
    let n = grid.cell_count();
    let p: Vec<f64> = (0..n).map(|i| (i as f64).sin() * 1e5 + 1.0 / 3.0).collect();
    let u: Vec<[f64; 3]> = (0..n)
        .map(|i| [i as f64, -(i as f64) * 0.1, 1e-300 * i as f64])
        .collect();
    for compress in [false, true] {
        let path = dir.join(format!("f{compress}.vti"));
        write_fields_vti(
            &path,
            &grid,
            &[
                ("pressure", FieldData::Scalar(&p)),
                ("velocity", FieldData::Vector(&u)),
            ],
            compress,
        )
        .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.contains("vtkZLibDataCompressor"), compress);
        let DataSet::ImageData { pieces, extent, .. } = read(&path).data else {
            panic!("not image data")
        };
        assert_eq!(extent.into_dims(), [7, 2, 5]);
        let Piece::Inline(piece) = &pieces[0] else {
            panic!("not inline")
        };
        assert_eq!(array(&piece.data.cell, "pressure"), p);
        let flat: Vec<f64> = u.iter().flatten().copied().collect();
        assert_eq!(array(&piece.data.cell, "velocity"), flat);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn field_length_mismatch_is_an_error_naming_the_field() {
    let dir = temp_dir("vti-len");
    let grid = Grid::from_extent([0.0; 3], [1.0; 3], [2, 2, 2]).unwrap();
    let ok = vec![0.0; 8];
    let short = vec![[0.0; 3]; 7];
    let path = dir.join("f.vti");
    let err = write_fields_vti(
        &path,
        &grid,
        &[
            ("p", FieldData::Scalar(&ok)),
            ("velocity", FieldData::Vector(&short)),
        ],
        false,
    )
    .unwrap_err();
    assert!(
        matches!(&err, OutputError::Length { name, expected: 8, found: 7, .. } if name == "velocity"),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains("'velocity' has 7 entries; expected 8"),
        "{err}"
    );
    assert!(!path.exists(), "nothing may be written on error");
    let dup = write_fields_vti(
        &path,
        &grid,
        &[("p", FieldData::Scalar(&ok)), ("p", FieldData::Scalar(&ok))],
        false,
    );
    assert!(matches!(dup, Err(OutputError::Name(n)) if n == "p"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn particles_round_trip_exactly() {
    let dir = temp_dir("vtp");
    let n = 5;
    let ids: Vec<u64> = (10..10 + n as u64).collect();
    let pos: Vec<[f64; 3]> = (0..n)
        .map(|i| [i as f64 * 0.1, 0.05, 1.0 / (i + 1) as f64])
        .collect();
    let radii: Vec<f64> = (0..n).map(|i| 1e-3 + i as f64 * 1e-5).collect();
    let vel: Vec<[f64; 3]> = (0..n).map(|i| [0.0, i as f64, -0.3]).collect();
    let omega: Vec<[f64; 3]> = (0..n).map(|i| [i as f64 * 7.0, 0.0, 1.5]).collect();
    let force: Vec<[f64; 3]> = (0..n).map(|i| [1e-6, 2e-6 * i as f64, -9.81e-5]).collect();
    let data = ParticleData {
        ids: &ids,
        positions: &pos,
        radii: &radii,
        velocities: &vel,
        angular_velocities: &omega,
        forces: &force,
    };
    for compress in [false, true] {
        let path = dir.join(format!("p{compress}.vtp"));
        write_particles_vtp(&path, &data, compress).unwrap();
        let DataSet::PolyData { pieces, .. } = read(&path).data else {
            panic!("not poly data")
        };
        let Piece::Inline(piece) = &pieces[0] else {
            panic!("not inline")
        };
        let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
        assert_eq!(piece.points.cast_into::<f64>().unwrap(), flat(&pos));
        assert_eq!(array(&piece.data.point, "radius"), radii);
        assert_eq!(
            array(&piece.data.point, "id"),
            ids.iter().map(|&i| i as f64).collect::<Vec<_>>()
        );
        assert_eq!(array(&piece.data.point, "velocity"), flat(&vel));
        assert_eq!(array(&piece.data.point, "angular_velocity"), flat(&omega));
        assert_eq!(array(&piece.data.point, "force"), flat(&force));
    }
    let bad = ParticleData {
        radii: &radii[..3],
        ..data
    };
    let err = write_particles_vtp(dir.join("bad.vtp"), &bad, false).unwrap_err();
    assert!(
        err.to_string()
            .contains("'radius' has 3 entries; expected 5"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn pvd_lists_files_and_times_and_reopens() {
    let dir = temp_dir("pvd");
    let grid = Grid::from_extent([0.0; 3], [1.0; 3], [2, 1, 2]).unwrap();
    let a = vec![1.0; 4];
    let mut series = VtkSeries::new(&dir, "fields", true, f64::NEG_INFINITY).unwrap();
    for t in [0.0, 0.01, 0.02] {
        series
            .write_fields(t, &grid, &[("a", FieldData::Scalar(&a))])
            .unwrap();
    }
    let text = std::fs::read_to_string(dir.join("fields.pvd")).unwrap();
    assert!(text.contains("type=\"Collection\""));
    let times: Vec<(f64, String)> = [
        "fields_000000.vti",
        "fields_000001.vti",
        "fields_000002.vti",
    ]
    .iter()
    .zip([0.0, 0.01, 0.02])
    .map(|(f, t)| (t, f.to_string()))
    .collect();
    let reopened = PvdCollection::reopen(dir.join("fields.pvd"), f64::INFINITY).unwrap();
    assert_eq!(reopened.entries(), &times[..]);
    for (_, f) in &times {
        assert!(dir.join(f).exists(), "{f} listed but missing");
    }
    // A restart at t = 0.01 drops the later entry and continues numbering after it.
    let mut again = VtkSeries::new(&dir, "fields", true, 0.01).unwrap();
    assert_eq!(again.pvd().entries().len(), 2);
    let p = again
        .write_fields(0.015, &grid, &[("a", FieldData::Scalar(&a))])
        .unwrap();
    assert!(p.ends_with("fields_000002.vti"));
    // No temporary files are left.
    assert!(
        std::fs::read_dir(&dir).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with('.'))
    );
    assert!(
        again
            .write_particles(
                0.02,
                &ParticleData {
                    ids: &[],
                    positions: &[],
                    radii: &[],
                    velocities: &[],
                    angular_velocities: &[],
                    forces: &[]
                }
            )
            .is_err(),
        "a field series must refuse particle files"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn csv_header_and_rows_parse_back_and_survive_reopening() {
    let dir = temp_dir("csv");
    let path = dir.join("diag.csv");
    let cols = [("t", "s"), ("mass", "kg"), ("front", "m")];
    {
        let mut s = CsvSeries::open(&path, &cols).unwrap();
        s.append(&[0.0, 1.0 / 3.0, 0.05715]).unwrap();
        s.append(&[0.01, 0.3333, 1e-300]).unwrap();
        assert!(s.append(&[1.0]).is_err());
    }
    {
        // A crash mid-row leaves a torn line: reopening drops only that line.
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap();
        f.write_all(b"0.02,0.33").unwrap();
    }
    let mut s = CsvSeries::open(&path, &cols).unwrap();
    s.append(&[0.02, -2.5, 7.0]).unwrap();
    let (header, rows) = read_csv(&path).unwrap();
    assert_eq!(header, ["t [s]", "mass [kg]", "front [m]"]);
    assert_eq!(
        rows,
        vec![
            vec![0.0, 1.0 / 3.0, 0.05715],
            vec![0.01, 0.3333, 1e-300],
            vec![0.02, -2.5, 7.0]
        ]
    );
    let err = CsvSeries::open(&path, &[("t", "s")]).unwrap_err();
    assert!(err.to_string().contains("existing header"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

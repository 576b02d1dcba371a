//! The `tessera render` command: a volume and a mesh to PNG (size, not
//! uniform, the backend printed; the volume PNG equals the library's
//! rendering), and errors (missing file, bad options).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tessera::grid::marschner_lobb;
use tessera::io::nrrd;
use tessera::render::backend::fit_camera;
use tessera::render::{cpu, Filter, Phong, TransferFunction, VolumeRender};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("render-cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tessera(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tessera"))
        .arg("render")
        .args(args)
        .output()
        .expect("run tessera")
}

/// The PNG's width, height and RGBA bytes.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::fs::File::open(path).unwrap())
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn ok(run: &Output) -> String {
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    stdout
}

#[test]
fn renders_a_volume() {
    let dir = scratch("volume");
    let g = marschner_lobb(17).unwrap();
    let volume = dir.join("ml.nrrd");
    nrrd::write(&g, &volume, &Default::default()).unwrap();
    let out = dir.join("ml.png");
    let (v, o) = (volume.to_str().unwrap(), out.to_str().unwrap());
    let args = [
        v,
        "--tf",
        "ramp:0.3:0.7",
        "--filter",
        "cubic",
        "--shade",
        "--size",
        "40x30",
        "--backend",
        "cpu",
        "-o",
        o,
    ];
    let stdout = ok(&tessera(&args));
    assert!(stdout.starts_with("backend: cpu reference\n"), "{stdout}");
    assert!(stdout.contains(&format!("wrote {o} (40x30")), "{stdout}");
    let (w, h, data) = decode(&out);
    assert_eq!((w, h), (40, 30));
    assert!(data.chunks(4).any(|p| p != &data[..4]), "not uniform");

    // The PNG is the library's image of the same parameters, quantised.
    let [lo, hi] = g.bounds();
    let mut p = VolumeRender::new(fit_camera(lo, hi).unwrap(), &g).unwrap();
    (p.width, p.height) = (40, 30);
    p.tf = TransferFunction::ramp(0.3, 0.7, 0.5, 256).unwrap();
    p.filter = Filter::CubicBSpline;
    p.shading = Some(Phong::default());
    assert_eq!(data, cpu::render_volume(&g, &p).unwrap().to_rgba8());

    // The automatic backend names itself; on the CPU it says why.
    let stdout = ok(&tessera(&[
        v, "--mode", "iso", "--iso", "0.5", "--size", "16x16", "-o", o,
    ]));
    assert!(stdout.starts_with("backend: "), "{stdout}");
    if stdout.starts_with("backend: cpu reference") {
        assert!(stdout.contains("notice: "), "{stdout}");
    }
    assert_eq!(decode(&out).0, 16);
}

#[test]
fn renders_a_mesh() {
    let dir = scratch("mesh");
    let mesh = dir.join("tri.obj");
    std::fs::write(
        &mesh,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let out = dir.join("tri.png");
    let stdout = ok(&tessera(&[
        mesh.to_str().unwrap(),
        "--size",
        "24x20",
        "--backend",
        "cpu",
        "-o",
        out.to_str().unwrap(),
    ]));
    assert!(stdout.contains("4 faces"), "{stdout}");
    let (w, h, data) = decode(&out);
    assert_eq!((w, h), (24, 20));
    assert_eq!(&data[..4], &[0, 0, 0, 255], "corner is the background");
    assert!(data.chunks(4).any(|p| p != &data[..4]), "not uniform");
}

#[test]
fn errors() {
    let dir = scratch("errors");
    let out = dir.join("x.png");
    let o = out.to_str().unwrap();
    let missing = dir.join("missing.nrrd");
    let run = tessera(&[missing.to_str().unwrap(), "-o", o]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("missing.nrrd"), "{stderr}");

    let volume = dir.join("ml.nrrd");
    nrrd::write(&marschner_lobb(9).unwrap(), &volume, &Default::default()).unwrap();
    let v = volume.to_str().unwrap();
    for (args, needle) in [
        (vec![v, "--mode", "iso", "-o", o], "--iso"),
        (vec![v, "--tf", "ramp:1", "-o", o], "ramp:LO:HI"),
        (vec![v, "--tf", "ramp:0.7:0.3", "-o", o], "range"),
        (vec![v, "--step", "0", "-o", o], "step"),
        // 7·10⁸ samples per ray once ran for minutes; the 9³ volume's
        // diagonal (13.86 voxels) allows steps from 1.057e-4.
        (vec![v, "--step", "1e-7", "-o", o], "at most 131072"),
        (
            vec![v, "--step", "1e-7", "--backend", "cpu", "-o", o],
            "1.057e-4",
        ),
        (vec![v, "--size", "0x4", "-o", o], "size"),
    ] {
        let run = tessera(&args);
        assert!(!run.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
    // The GPU backend either runs or says that there is none.
    let run = tessera(&[v, "--backend", "gpu", "--size", "8x8", "-o", o]);
    if !run.status.success() {
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains("GPU"), "{stderr}");
    }
    assert!(!out.exists() || run.status.success());
}

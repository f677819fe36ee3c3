//! The CLI never panics on user input: a table of malformed files and arguments, each run
//! through the real binary in a fresh folder, each expecting a non-zero exit, an `error:`
//! message that names the file and the field where there is one, and no `panicked` in stderr.
//!
//! A row is `(name, files, args, needles)`: `files` are written into the folder first
//! (`name/` makes a directory), `args` are the command line, and every needle must appear in
//! stderr. The summary of the table is in docs/reliability.md.

mod common;

use std::path::Path;

/// A room PGM: `w × h` free pixels inside a 2-pixel occupied border.
fn room_pgm(w: usize, h: usize) -> Vec<u8> {
    let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
    for r in 0..h {
        for c in 0..w {
            let border = r < 2 || c < 2 || r + 2 >= h || c + 2 >= w;
            bytes.push(if border { 0 } else { 254 });
        }
    }
    bytes
}

/// A tiny valid 8-bit greyscale PNG (`w × h`, all free), written by the image crate.
fn room_png(w: u32, h: u32) -> Vec<u8> {
    let img = image::GrayImage::from_pixel(w, h, image::Luma([254u8]));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("PNG encodes");
    out.into_inner()
}

const SCENE: &str = "region = [[0, 0], [6, 0], [6, 4], [0, 4]]
[start]
position = [1.0, 1.0]
heading_deg = 90
[[wall]]
points = [[0, 0], [6, 0], [6, 4], [0, 4]]
closed = true
[[wall]]
points = [[3, 0], [3, 2.5]]
";

const YAML: &str = "image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

type Row = (
    &'static str,
    Vec<(&'static str, Vec<u8>)>,
    Vec<&'static str>,
    Vec<&'static str>,
);

fn scene_file(text: String) -> Vec<(&'static str, Vec<u8>)> {
    vec![("s.toml", text.into_bytes())]
}

fn yaml_map(yaml: String) -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("map.yaml", yaml.into_bytes()),
        ("room.pgm", room_pgm(40, 40)),
    ]
}

fn plan(json: &str) -> Vec<(&'static str, Vec<u8>)> {
    vec![("plan.json", json.as_bytes().to_vec())]
}

const SHOW: [&str; 5] = ["scene", "show", "s.toml", "--out", "s.png"];
const IMPORT_YAML: [&str; 5] = ["scene", "import", "map.yaml", "--out", "o.toml"];
const IMPORT_PLAN: [&str; 5] = ["scene", "import", "plan.json", "--out", "o.toml"];

fn table() -> Vec<Row> {
    let pgm = room_pgm(40, 40);
    let png = room_png(40, 40);
    vec![
        // --- scene TOML ---
        (
            "toml syntax error",
            scene_file("region = [[0, 0]\n[start\n".into()),
            SHOW.into(),
            vec!["s.toml", "line"],
        ),
        (
            "toml unknown field",
            scene_file(SCENE.replace("heading_deg = 90", "heading_deg = 90\nspeed = 3")),
            SHOW.into(),
            vec!["s.toml", "speed", "unknown field"],
        ),
        (
            "toml wrong type",
            scene_file(SCENE.replace("position = [1.0, 1.0]", "position = \"here\"")),
            SHOW.into(),
            vec!["s.toml", "position"],
        ),
        (
            "toml NaN point",
            scene_file(SCENE.replace("[3, 2.5]", "[3, nan]")),
            SHOW.into(),
            vec!["s.toml", "wall[1].points[1]", "finite"],
        ),
        (
            "toml infinite heading",
            scene_file(SCENE.replace("heading_deg = 90", "heading_deg = inf")),
            SHOW.into(),
            vec!["s.toml", "start.heading_deg"],
        ),
        (
            "toml wall of one point",
            scene_file(SCENE.replace("[[3, 0], [3, 2.5]]", "[[3, 0]]")),
            SHOW.into(),
            vec!["s.toml", "wall[1].points", "at least 2"],
        ),
        (
            "toml wall of no points",
            scene_file(SCENE.replace("[[3, 0], [3, 2.5]]", "[]")),
            SHOW.into(),
            vec!["s.toml", "wall[1].points"],
        ),
        (
            "toml zero-length wall",
            scene_file(SCENE.replace("[[3, 0], [3, 2.5]]", "[[3, 0], [3, 0]]")),
            SHOW.into(),
            vec!["s.toml", "wall[1].points[1]", "zero-length"],
        ),
        (
            "toml closed wall of two points",
            scene_file(SCENE.replace("[[3, 0], [3, 2.5]]", "[[3, 0], [3, 2.5]]\nclosed = true")),
            SHOW.into(),
            vec!["s.toml", "wall[1].closed"],
        ),
        (
            "toml self-intersecting region",
            scene_file(SCENE.replace(
                "region = [[0, 0], [6, 0], [6, 4], [0, 4]]",
                "region = [[0, 0], [6, 4], [6, 0], [0, 4]]",
            )),
            SHOW.into(),
            vec!["s.toml", "region", "self-intersecting"],
        ),
        (
            "toml region of two points",
            scene_file(SCENE.replace(
                "region = [[0, 0], [6, 0], [6, 4], [0, 4]]",
                "region = [[0, 0], [6, 0]]",
            )),
            SHOW.into(),
            vec!["s.toml", "region", "at least 3"],
        ),
        (
            "toml zero-area region",
            scene_file(SCENE.replace(
                "region = [[0, 0], [6, 0], [6, 4], [0, 4]]",
                "region = [[0, 0], [3, 0], [6, 0]]",
            )),
            SHOW.into(),
            vec!["s.toml", "region"],
        ),
        (
            "toml missing region",
            scene_file(SCENE.replace("region = [[0, 0], [6, 0], [6, 4], [0, 4]]", "")),
            SHOW.into(),
            vec!["s.toml", "region", "missing"],
        ),
        (
            "toml missing start",
            scene_file(
                SCENE
                    .replace("[start]\n", "")
                    .replace("position = [1.0, 1.0]\nheading_deg = 90\n", ""),
            ),
            SHOW.into(),
            vec!["s.toml", "start", "missing"],
        ),
        (
            "toml start outside the region",
            scene_file(SCENE.replace("position = [1.0, 1.0]", "position = [9.0, 1.0]")),
            SHOW.into(),
            vec!["s.toml", "start.position", "outside"],
        ),
        (
            "toml start against a wall",
            scene_file(SCENE.replace("position = [1.0, 1.0]", "position = [2.9, 1.0]")),
            SHOW.into(),
            vec!["s.toml", "start.position", "radius"],
        ),
        (
            "toml empty file",
            scene_file(String::new()),
            SHOW.into(),
            vec!["s.toml", "region"],
        ),
        (
            "toml binary garbage",
            vec![("s.toml", vec![0xff, 0xfe, 0x00, 0x80, 0x81])],
            SHOW.into(),
            vec!["s.toml", "file"],
        ),
        (
            "explore with a malformed scene",
            scene_file(SCENE.replace("[3, 2.5]", "[3, nan]")),
            vec!["explore", "--scene", "s.toml", "--out", "run"],
            vec!["s.toml", "wall[1].points[1]"],
        ),
        // --- ROS YAML + image ---
        (
            "yaml missing image",
            yaml_map(YAML.replace("image: room.pgm\n", "")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "image", "missing"],
        ),
        (
            "yaml image not found",
            yaml_map(YAML.replace("room.pgm", "nothere.pgm")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "image", "not found"],
        ),
        (
            "yaml negative resolution",
            yaml_map(YAML.replace("resolution: 0.05", "resolution: -0.05")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "resolution", "positive"],
        ),
        (
            "yaml zero resolution",
            yaml_map(YAML.replace("resolution: 0.05", "resolution: 0")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "resolution"],
        ),
        (
            "yaml NaN resolution",
            yaml_map(YAML.replace("resolution: 0.05", "resolution: .nan")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "resolution"],
        ),
        (
            "yaml threshold above 1",
            yaml_map(YAML.replace("occupied_thresh: 0.65", "occupied_thresh: 1.5")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "occupied_thresh"],
        ),
        (
            "yaml threshold not a number",
            yaml_map(YAML.replace("free_thresh: 0.196", "free_thresh: low")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "free_thresh"],
        ),
        (
            "yaml free above occupied",
            yaml_map(YAML.replace("free_thresh: 0.196", "free_thresh: 0.9")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "free_thresh"],
        ),
        (
            "yaml origin of two numbers",
            yaml_map(YAML.replace("[0.0, 0.0, 0.0]", "[0.0, 0.0]")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "origin"],
        ),
        (
            "yaml bad mode",
            yaml_map(YAML.to_string() + "mode: fancy\n"),
            IMPORT_YAML.into(),
            vec!["map.yaml", "mode"],
        ),
        (
            "yaml bad negate",
            yaml_map(YAML.replace("negate: 0", "negate: 2")),
            IMPORT_YAML.into(),
            vec!["map.yaml", "negate"],
        ),
        (
            "yaml syntax error",
            yaml_map("image: [room.pgm\n".into()),
            IMPORT_YAML.into(),
            vec!["map.yaml", "file"],
        ),
        (
            "yaml a list, not a mapping",
            yaml_map("- image\n- resolution\n".into()),
            IMPORT_YAML.into(),
            vec!["map.yaml", "file"],
        ),
        (
            "yaml empty",
            yaml_map(String::new()),
            IMPORT_YAML.into(),
            vec!["map.yaml", "file"],
        ),
        (
            "yaml image is a directory",
            vec![
                ("map.yaml", YAML.as_bytes().to_vec()),
                ("room.pgm/", vec![]),
            ],
            IMPORT_YAML.into(),
            vec!["map.yaml", "image"],
        ),
        (
            "yaml with a truncated PGM",
            vec![
                ("map.yaml", YAML.as_bytes().to_vec()),
                ("room.pgm", pgm[..pgm.len() / 2].to_vec()),
            ],
            IMPORT_YAML.into(),
            vec!["map.yaml", "image", "room.pgm"],
        ),
        (
            "yaml with a PGM that is all wall",
            vec![
                ("map.yaml", YAML.as_bytes().to_vec()),
                ("room.pgm", {
                    let mut b = b"P5\n8 8\n255\n".to_vec();
                    b.extend([0u8; 64]);
                    b
                }),
            ],
            IMPORT_YAML.into(),
            vec!["map.yaml", "image", "no free space"],
        ),
        (
            "yaml with a PGM too narrow for the robot",
            vec![
                ("map.yaml", YAML.as_bytes().to_vec()),
                ("room.pgm", room_pgm(8, 8)),
            ],
            IMPORT_YAML.into(),
            vec!["map.yaml", "image", "wide enough"],
        ),
        // --- raw images ---
        (
            "raw image without --resolution",
            vec![("room.pgm", pgm.clone())],
            vec!["scene", "import", "room.pgm", "--out", "o.toml"],
            vec!["room.pgm", "resolution", "--resolution"],
        ),
        (
            "raw image with --resolution 0",
            vec![("room.pgm", pgm.clone())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution",
                "0",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "resolution"],
        ),
        (
            "raw image with --resolution -1",
            vec![("room.pgm", pgm.clone())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution=-1",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "resolution"],
        ),
        (
            "raw image with --resolution NaN",
            vec![("room.pgm", pgm.clone())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution",
                "NaN",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "resolution"],
        ),
        (
            "raw image at 1e300 m per pixel",
            vec![("room.pgm", pgm.clone())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution",
                "1e300",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "check the units"],
        ),
        (
            "truncated PGM",
            vec![("room.pgm", pgm[..30].to_vec())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution",
                "0.05",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "image"],
        ),
        (
            "PGM header only",
            vec![("room.pgm", b"P5\n".to_vec())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution",
                "0.05",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "image"],
        ),
        (
            "PGM of zero size",
            vec![("room.pgm", b"P5\n0 0\n255\n".to_vec())],
            vec![
                "scene",
                "import",
                "room.pgm",
                "--resolution",
                "0.05",
                "--out",
                "o.toml",
            ],
            vec!["room.pgm", "image"],
        ),
        (
            "truncated PNG",
            vec![("room.png", png[..png.len() / 2].to_vec())],
            vec![
                "scene",
                "import",
                "room.png",
                "--resolution",
                "0.05",
                "--out",
                "o.toml",
            ],
            vec!["room.png", "image"],
        ),
        (
            "PNG that is text",
            vec![("room.png", b"not an image at all".to_vec())],
            vec![
                "scene",
                "import",
                "room.png",
                "--resolution",
                "0.05",
                "--out",
                "o.toml",
            ],
            vec!["room.png", "image"],
        ),
        (
            "empty PNG",
            vec![("room.png", Vec::new())],
            vec![
                "scene",
                "import",
                "room.png",
                "--resolution",
                "0.05",
                "--out",
                "o.toml",
            ],
            vec!["room.png", "image"],
        ),
        (
            "image spec with a bad resolution",
            vec![("room.pgm", pgm.clone())],
            vec!["explore", "--scene", "room.pgm@abc", "--out", "run"],
            vec!["room.pgm", "resolution"],
        ),
        (
            "image spec with a negative resolution",
            vec![("room.pgm", pgm.clone())],
            vec!["explore", "--scene", "room.pgm@-0.05", "--out", "run"],
            vec!["room.pgm", "resolution"],
        ),
        // --- HouseExpo ---
        (
            "houseexpo two vertices",
            plan(r#"{"verts": [[0, 0], [4, 0]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "verts", "at least 3"],
        ),
        (
            "houseexpo no verts",
            plan(r#"{"id": "x"}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "verts", "missing"],
        ),
        (
            "houseexpo NaN vertex",
            plan(r#"{"verts": [[0, 0], [4, 0], [NaN, 3]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "file", "JSON"],
        ),
        (
            "houseexpo overflowing vertex",
            plan(r#"{"verts": [[0, 0], [4, 0], [1e999, 3]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json"],
        ),
        (
            "houseexpo vertex not a pair",
            plan(r#"{"verts": [[0, 0], [4, 0], [4]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "verts[2]"],
        ),
        (
            "houseexpo vertex of strings",
            plan(r#"{"verts": [[0, 0], [4, 0], ["4", "3"]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "verts[2]"],
        ),
        (
            "houseexpo self-intersecting",
            plan(r#"{"verts": [[0, 0], [4, 3], [4, 0], [0, 3]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "region", "self-intersecting"],
        ),
        (
            "houseexpo collinear",
            plan(r#"{"verts": [[0, 0], [2, 0], [4, 0]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "verts"],
        ),
        (
            "houseexpo vertex outside bbox",
            plan(
                r#"{"bbox": {"min": [0, 0], "max": [4, 3]}, "verts": [[0, 0], [4, 0], [4, 9], [0, 3]]}"#,
            ),
            IMPORT_PLAN.into(),
            vec!["plan.json", "verts[2]", "bbox"],
        ),
        (
            "houseexpo bbox reversed",
            plan(
                r#"{"bbox": {"min": [4, 3], "max": [0, 0]}, "verts": [[0, 0], [4, 0], [4, 3], [0, 3]]}"#,
            ),
            IMPORT_PLAN.into(),
            vec!["plan.json", "bbox"],
        ),
        (
            "houseexpo not an object",
            plan("[1, 2, 3]"),
            IMPORT_PLAN.into(),
            vec!["plan.json", "file"],
        ),
        (
            "houseexpo truncated",
            plan(r#"{"verts": [[0, 0], [4, 0"#),
            IMPORT_PLAN.into(),
            vec!["plan.json", "file", "line"],
        ),
        (
            "houseexpo too small for the robot",
            plan(r#"{"verts": [[0, 0], [0.3, 0], [0.3, 0.3], [0, 0.3]]}"#),
            IMPORT_PLAN.into(),
            vec!["plan.json"],
        ),
        // --- poses and numbers on the command line ---
        (
            "render pose of two numbers",
            vec![],
            vec![
                "render", "--scene", "basic", "--pose", "1,2", "--out", "v.png",
            ],
            vec!["pose"],
        ),
        (
            "render pose not numbers",
            vec![],
            vec![
                "render", "--scene", "basic", "--pose", "a,b,c", "--out", "v.png",
            ],
            vec!["pose", "not a number"],
        ),
        (
            "render pose NaN",
            vec![],
            vec![
                "render", "--scene", "basic", "--pose", "1,2,nan", "--out", "v.png",
            ],
            vec!["pose", "finite"],
        ),
        (
            "render pose empty",
            vec![],
            vec!["render", "--scene", "basic", "--pose", "", "--out", "v.png"],
            vec!["pose"],
        ),
        (
            "render pose with an empty part",
            vec![],
            vec![
                "render", "--scene", "basic", "--pose", "1,,2", "--out", "v.png",
            ],
            vec!["pose"],
        ),
        (
            "render --fov-deg 0",
            vec![],
            vec![
                "render",
                "--scene",
                "basic",
                "--pose",
                "1,1,0",
                "--fov-deg",
                "0",
                "--out",
                "v.png",
            ],
            vec!["fov"],
        ),
        (
            "render --fov-deg NaN",
            vec![],
            vec![
                "render",
                "--scene",
                "basic",
                "--pose",
                "1,1,0",
                "--fov-deg",
                "NaN",
                "--out",
                "v.png",
            ],
            vec!["fov"],
        ),
        (
            "render --width 0",
            vec![],
            vec![
                "render", "--scene", "basic", "--pose", "1,1,0", "--width", "0", "--out", "v.png",
            ],
            vec!["width"],
        ),
        (
            "explore --planner unknown name",
            vec![],
            vec![
                "explore",
                "--strategy",
                "whole-map",
                "--planner",
                "speed=2",
                "--out",
                "run",
            ],
            vec!["--planner", "unknown setting `speed`", "half_life_s"],
        ),
        (
            "explore --planner half-life 0",
            vec![],
            vec![
                "explore",
                "--strategy",
                "whole-map",
                "--planner",
                "half_life_s=0",
                "--out",
                "run",
            ],
            vec!["--planner", "half_life_s must be a positive"],
        ),
        (
            "explore --planner with the joint strategy",
            vec![],
            vec!["explore", "--planner", "half_life_s=15", "--out", "run"],
            vec!["--planner applies to --strategy whole-map"],
        ),
        (
            "nbv pose of four numbers",
            vec![],
            vec!["nbv", "--pose", "0,0,0,0", "--corner", "2,1", "--r", "1"],
            vec!["pose"],
        ),
        (
            "nbv --r 0",
            vec![],
            vec!["nbv", "--pose", "0,0,0", "--corner", "2,1", "--r", "0"],
            vec!["r"],
        ),
        (
            "nbv --r NaN",
            vec![],
            vec!["nbv", "--pose", "0,0,0", "--corner", "2,1", "--r", "NaN"],
            vec!["r"],
        ),
        (
            "nbv corner not a pair",
            vec![],
            vec!["nbv", "--pose", "0,0,0", "--corner", "2", "--r", "1"],
            vec!["corner"],
        ),
        (
            "nbv no corner",
            vec![],
            vec!["nbv", "--pose", "0,0,0", "--r", "1"],
            vec!["corner"],
        ),
        (
            "scene import --start of two numbers",
            yaml_map(YAML.into()),
            vec![
                "scene", "import", "map.yaml", "--start", "1,2", "--out", "o.toml",
            ],
            vec!["--start"],
        ),
        (
            "scene import --start outside the map",
            yaml_map(YAML.into()),
            vec![
                "scene",
                "import",
                "map.yaml",
                "--start",
                "-50,-50,0",
                "--out",
                "o.toml",
            ],
            vec!["map.yaml", "start"],
        ),
        (
            "mapbuild --start bad",
            vec![],
            vec!["mapbuild", "--start", "x,y", "--out", "mb"],
            vec!["start"],
        ),
        (
            "explore --max-moves -1",
            vec![],
            vec!["explore", "--max-moves", "-1", "--out", "run"],
            vec!["--max-moves"],
        ),
        (
            "explore --max-moves not a number",
            vec![],
            vec!["explore", "--max-moves", "many", "--out", "run"],
            vec!["--max-moves"],
        ),
        (
            "explore --max-distance NaN",
            vec![],
            vec!["explore", "--max-distance", "NaN", "--out", "run"],
            vec!["--max-distance"],
        ),
        (
            "explore --max-time negative",
            vec![],
            vec!["explore", "--max-time=-1", "--out", "run"],
            vec!["--max-time"],
        ),
        (
            "explore --max-time NaN",
            vec![],
            vec!["explore", "--max-time", "NaN", "--out", "run"],
            vec!["--max-time"],
        ),
        (
            "explore --motion unknown key",
            vec![],
            vec!["explore", "--motion", "speed=1", "--out", "run"],
            vec!["--motion", "speed"],
        ),
        (
            "explore --motion not a number",
            vec![],
            vec!["explore", "--motion", "drive=fast", "--out", "run"],
            vec!["--motion", "drive"],
        ),
        (
            "explore --motion zero turn rate",
            vec![],
            vec!["explore", "--motion", "turn=0", "--out", "run"],
            vec!["--motion", "turn"],
        ),
        (
            "bench --max-time inf",
            vec![],
            vec!["bench", "--max-time", "inf", "--out", "b"],
            vec!["--max-time"],
        ),
        (
            "bench --max-distance negative",
            vec![],
            vec!["bench", "--max-distance=-2", "--out", "b"],
            vec!["--max-distance"],
        ),
        (
            "bench --motion negative view",
            vec![],
            vec!["bench", "--motion", "view=-1", "--out", "b"],
            vec!["--motion", "view"],
        ),
        (
            "explore --moves negative",
            vec![],
            vec!["explore", "--moves=0,-1", "--out", "run"],
            vec!["--moves"],
        ),
        (
            "explore --corner-noise of one number",
            vec![],
            vec!["explore", "--corner-noise", "1", "--out", "run"],
            vec!["--corner-noise"],
        ),
        (
            "explore --odometry-noise negative",
            vec![],
            vec!["explore", "--odometry-noise=0.1,-1", "--out", "run"],
            vec!["--odometry-noise"],
        ),
        (
            "explore --path-rule unknown",
            vec![],
            vec!["explore", "--path-rule", "anywhere", "--out", "run"],
            vec!["--path-rule", "certified"],
        ),
        (
            "bench --path-rule unknown",
            vec![],
            vec!["bench", "--path-rule", "anywhere", "--out", "b"],
            vec!["--path-rule", "certified"],
        ),
        (
            "explore --r 0",
            vec![],
            vec![
                "explore",
                "--strategy",
                "corners",
                "--r",
                "0",
                "--out",
                "run",
            ],
            vec!["--r"],
        ),
        (
            "explore unknown strategy",
            vec![],
            vec!["explore", "--strategy", "teleport", "--out", "run"],
            vec!["teleport"],
        ),
        (
            "explore unknown sensor",
            vec![],
            vec!["explore", "--sensor", "lidar", "--out", "run"],
            vec!["lidar"],
        ),
        (
            "explore generated with a bad seed",
            vec![],
            vec!["explore", "--scene", "generated:abc", "--out", "run"],
            vec!["generated:abc"],
        ),
        (
            "explore generated with zero rooms",
            vec![],
            vec!["explore", "--scene", "generated:1:0", "--out", "run"],
            vec!["generated:1:0"],
        ),
        (
            "bench --jobs 0",
            vec![],
            vec!["bench", "--jobs", "0", "--seeds", "1", "--out", "b"],
            vec!["jobs"],
        ),
        (
            "bench --seeds 0",
            vec![],
            vec!["bench", "--seeds", "0", "--out", "b"],
            vec!["seeds"],
        ),
        (
            "bench unknown suite",
            vec![],
            vec!["bench", "--suite", "nowhere", "--out", "b"],
            vec!["nowhere"],
        ),
        (
            "bench unknown strategy",
            vec![],
            vec!["bench", "--strategies", "joint,teleport", "--out", "b"],
            vec!["teleport"],
        ),
        // --- missing files, directories instead of files ---
        (
            "explore nonexistent scene",
            vec![],
            vec!["explore", "--scene", "nosuch.toml", "--out", "run"],
            vec!["nosuch.toml", "no such file"],
        ),
        (
            "explore scene is a directory",
            vec![("s.toml/", vec![])],
            vec!["explore", "--scene", "s.toml", "--out", "run"],
            vec!["s.toml", "file"],
        ),
        (
            "scene import nonexistent map",
            vec![],
            vec!["scene", "import", "nosuch.yaml", "--out", "o.toml"],
            vec!["nosuch.yaml"],
        ),
        (
            "scene import a directory",
            vec![("map.yaml/", vec![])],
            vec!["scene", "import", "map.yaml", "--out", "o.toml"],
            vec!["map.yaml", "file"],
        ),
        (
            "scene import unknown extension",
            vec![("map.bmp", b"BM".to_vec())],
            vec!["scene", "import", "map.bmp", "--out", "o.toml"],
            vec!["map.bmp", "unknown map format"],
        ),
        (
            "scene import output onto a directory",
            {
                let mut files = yaml_map(YAML.into());
                files.push(("o.toml/", vec![]));
                files
            },
            vec!["scene", "import", "map.yaml", "--out", "o.toml"],
            vec!["o.toml"],
        ),
        (
            "scene import-all of a file",
            vec![("f.txt", b"x".to_vec())],
            vec!["scene", "import-all", "f.txt"],
            vec!["f.txt", "not a folder"],
        ),
        (
            "scene show unknown name",
            vec![],
            vec!["scene", "show", "nowhere"],
            vec!["nowhere"],
        ),
        (
            "explore output is a file",
            vec![("run", b"x".to_vec())],
            vec!["explore", "--max-moves", "1", "--out", "run"],
            vec!["run"],
        ),
        (
            "report of a missing folder",
            vec![],
            vec!["report", "nosuch"],
            vec!["nosuch"],
        ),
        (
            "report of a folder without a replay",
            vec![("run/", vec![]), ("run/summary.json", b"{}".to_vec())],
            vec!["report", "run"],
            vec!["run"],
        ),
        (
            "report with a corrupt replay",
            vec![
                ("run/", vec![]),
                ("run/summary.json", b"{}".to_vec()),
                ("run/replay.json", b"{\"moves\": [".to_vec()),
            ],
            vec!["report", "run"],
            vec!["replay.json"],
        ),
        (
            "compare a missing run",
            vec![],
            vec!["compare", "nosuch", "--out", "c.png"],
            vec!["nosuch"],
        ),
        (
            "compare a corrupt summary",
            vec![
                ("run/", vec![]),
                ("run/summary.json", b"{not json".to_vec()),
            ],
            vec!["compare", "run", "--out", "c.png"],
            vec!["summary.json"],
        ),
        (
            "calibrate a missing chart",
            vec![],
            vec!["calibrate", "--chart", "nosuch.csv"],
            vec!["nosuch.csv"],
        ),
        (
            "calibrate a garbage chart",
            vec![("chart.csv", b"a,b,c\n1,2\nx,y,z,w\n".to_vec())],
            vec!["calibrate", "--chart", "chart.csv"],
            vec!["chart.csv"],
        ),
        (
            "calibrate an empty chart",
            vec![("chart.csv", Vec::new())],
            vec!["calibrate", "--chart", "chart.csv"],
            vec!["chart.csv"],
        ),
        (
            "mapbuild missing frames folder",
            vec![],
            vec!["mapbuild", "--frames-dir", "nosuch", "--out", "mb"],
            vec!["nosuch"],
        ),
        (
            "mapbuild frames folder without odometry",
            vec![("frames/", vec![]), ("frames/0000.png", png.clone())],
            vec!["mapbuild", "--frames-dir", "frames", "--out", "mb"],
            vec!["odometry.csv"],
        ),
        (
            "mapbuild corrupt odometry",
            vec![
                ("frames/", vec![]),
                ("frames/0000.png", png.clone()),
                ("frames/odometry.csv", b"frame,x\n0000.png,zz\n".to_vec()),
            ],
            vec!["mapbuild", "--frames-dir", "frames", "--out", "mb"],
            vec!["odometry.csv"],
        ),
        (
            "mapbuild missing camera file",
            vec![],
            vec!["mapbuild", "--camera", "nosuch.json", "--out", "mb"],
            vec!["nosuch.json"],
        ),
    ]
}

fn write_files(dir: &Path, files: &[(&str, Vec<u8>)]) {
    for (name, bytes) in files {
        let path = dir.join(name.trim_end_matches('/'));
        if name.ends_with('/') {
            std::fs::create_dir_all(&path).expect("test folder");
        } else {
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).expect("test folder");
            }
            std::fs::write(&path, bytes).expect("test file");
        }
    }
}

#[test]
fn malformed_files_and_arguments_fail_cleanly() {
    let mut failures = Vec::new();
    let rows = table();
    for (name, files, args, needles) in &rows {
        let dir = tempfile::tempdir().expect("temp dir");
        write_files(dir.path(), files);
        let out = common::vantage(args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        let mut problems = Vec::new();
        if out.status.success() {
            problems.push("exited 0".to_string());
        }
        if stderr.contains("panicked") {
            problems.push("panicked".to_string());
        }
        if !stderr.contains("error:") {
            problems.push("no `error:` message".to_string());
        }
        for n in needles {
            if !stderr.contains(n) {
                problems.push(format!("stderr lacks {n:?}"));
            }
        }
        if !problems.is_empty() {
            failures.push(format!(
                "{name} ({}): {}\n  stderr: {}",
                args.join(" "),
                problems.join(", "),
                stderr.trim()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        rows.len(),
        failures.join("\n")
    );
    println!("{} malformed inputs rejected cleanly", rows.len());
}

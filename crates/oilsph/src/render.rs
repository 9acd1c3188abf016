//! `oilsph render`: PNG frames and an animated GIF of a run's output folder.

use crate::cli::RenderArgs;
use crate::{EXIT_INPUT, EXIT_OK};
use oilsph_io::render::Field;
use oilsph_run::pictures::{render_run, snapshots, RenderOptions};

pub(crate) fn run(a: &RenderArgs) -> i32 {
    let Some(field) = Field::parse(&a.field) else {
        eprintln!(
            "error: --field {}: unknown field; fix: use phase, pressure or speed",
            a.field
        );
        return EXIT_INPUT;
    };
    let region = match a.region.as_slice() {
        [] => None,
        [x0, y0, x1, y1] if x0 < x1 && y0 < y1 => Some(([*x0, *y0], [*x1, *y1])),
        _ => {
            eprintln!("error: --region: expected xmin,ymin,xmax,ymax with min < max; fix: e.g. --region 10,1,16,3.5");
            return EXIT_INPUT;
        }
    };
    if a.width < 64 || a.width > 8192 {
        eprintln!(
            "error: --width {}: out of range; fix: give 64 to 8192 pixels",
            a.width
        );
        return EXIT_INPUT;
    }
    let times = if a.times.is_empty() {
        match snapshots(&a.out) {
            Ok(s) if !s.is_empty() => vec![s[0].0, s[s.len() / 2].0, s[s.len() - 1].0],
            Ok(_) => Vec::new(),
            Err(e) => {
                eprintln!("error: {e:#}");
                return EXIT_INPUT;
            }
        }
    } else {
        a.times.clone()
    };
    let opts = RenderOptions {
        times,
        field,
        width: a.width,
        gif_every: (!a.no_gif).then_some(a.gif_every),
        region,
        frames_dir: None,
    };
    match render_run(&a.out, &opts) {
        Ok(files) => {
            for f in files {
                println!("{}", f.display());
            }
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_INPUT
        }
    }
}

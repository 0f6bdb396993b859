//! What the window draws: the picture scaled to the window with its words, what lies over it
//! (a click's tree, the magnifier, the help), the strip under it, and the title, each
//! describing the frame on screen and nothing else.

use image::{RgbImage, imageops};

use super::compare::{Composed, HeatMax, View, Words, draw_words};
use super::hud::{self, Hud, exposure_words};
use super::job::Job;
use super::keys::help_panel_lines;
use super::labels::by_interest;
use super::pointer::cursor_words;
use super::progressive::Pass;
use super::text::{Layout, line_height, panel};
use super::{Class, Setup};
use crate::lesson::Lesson;
use crate::render::Frame;

/// What the window draws over the picture, and the picture as last drawn.
#[derive(Default)]
pub(super) struct Screen {
    /// The picture scaled to the window with its words, until something it shows changes.
    pub(super) picture: Option<RgbImage>,
    /// The same picture at the frames' size, without words (what the magnifier blows up).
    source: Option<RgbImage>,
    /// What the strip says of it: why a view asked for is not shown, the heat-map's maximum.
    note_and_max: (Option<String>, Option<HeatMax>),
    /// A click's value and ray tree, until a key or a new frame makes it stale.
    pub(super) inspected: Option<Vec<String>>,
    /// The magnifier follows the cursor (Z).
    pub(super) magnifier: bool,
    /// The keys over the picture (H).
    pub(super) help: bool,
    /// A word for the room about the last thing done ("wrote out/...", "A let go: ...").
    pub(super) note: Option<String>,
    /// The picture's pixel under the cursor.
    pub(super) cursor: Option<(u32, u32)>,
    /// The title last set, so that it is set only when it changes.
    title: String,
}

/// Each side's label on the picture and in the strip, and what the strip's first line is.
struct Sides {
    /// "A: tir on", "B: tir off (preview 1 spp, full frame 37 %)"; without an A, `b` is every
    /// setting, concept first.
    a: String,
    b: String,
}

impl<L: Lesson> Class<'_, L> {
    /// The window's pixels (picture and strip, as minifb's 0RGB); sets the title.
    pub(super) fn draw(&mut self, job: Option<&Job<'_, L>>) -> Vec<u32> {
        let layout = self.layout;
        let (width, height) = layout.window;
        let mut canvas = RgbImage::from_pixel(width, height, hud::BACKGROUND);
        if self.screen.picture.is_none()
            && let Some(composed) = self.composed()
        {
            self.screen.picture = Some(self.scaled_picture(&composed, job));
            self.screen.note_and_max = (composed.note, composed.heat_max);
            self.screen.source = Some(composed.image);
        }
        if let Some(picture) = &self.screen.picture {
            let mut picture = picture.clone();
            self.draw_overlays(&mut picture);
            let (left, top, _, _) = layout.picture;
            imageops::replace(&mut canvas, &picture, left as i64, top as i64);
        }
        let hud = self.hud(job);
        let lines = hud.lines(width, layout.px);
        let strip = hud::draw(width, layout.px, &lines);
        imageops::replace(&mut canvas, &strip, 0, layout.strip_top() as i64);
        let title = self.title(&hud);
        if title != self.screen.title {
            self.window.set_title(&title);
            self.screen.title = title;
        }
        canvas
            .pixels()
            .map(|p| u32::from_be_bytes([0, p.0[0], p.0[1], p.0[2]]))
            .collect()
    }

    /// The picture as composed at the frames' size: `None` before the first frame.
    fn composed(&self) -> Option<Composed> {
        let (frame, _, pass) = self.shown()?;
        Some(
            self.ab
                .compose(frame, pass == Pass::Full, self.exposure, self.show_acne),
        )
    }

    /// `composed` scaled into the window with the words of its view.
    fn scaled_picture(&self, composed: &Composed, job: Option<&Job<'_, L>>) -> RgbImage {
        let mut picture = self.layout.scale(&composed.image);
        let (_, _, w, _) = self.layout.picture;
        let divider = (self.ab.divider as u64 * w as u64 / self.settings.width as u64) as u32;
        self.write_words(&mut picture, composed, divider, self.layout.px, job);
        picture
    }

    /// The picture shown, at the frames' size and without words, as last drawn.
    pub(super) fn composed_image(&self) -> Option<&RgbImage> {
        self.screen.source.as_ref()
    }

    /// The picture as P saves it: at the frames' own size, with the words of its view in
    /// letters for that size.
    pub(super) fn picture_at_own_size(&self) -> Option<RgbImage> {
        let mut composed = self.composed()?;
        let opening = Layout::opening((self.settings.width, self.settings.height), self.ui_scale);
        let mut image = std::mem::take(&mut composed.image);
        self.write_words(&mut image, &composed, self.ab.divider, opening.px, None);
        Some(image)
    }

    /// The labels of the view on `picture`: nothing with no A, each side's with one.
    fn write_words(
        &self,
        picture: &mut RgbImage,
        composed: &Composed,
        divider: u32,
        px: u32,
        job: Option<&Job<'_, L>>,
    ) {
        if self.ab.a.is_none() || composed.note.is_some() {
            return;
        }
        let sides = self.sides(job);
        let words = Words {
            a: &sides.a,
            b: &sides.b,
            heat_max: composed.heat_max,
        };
        draw_words(picture, composed.view, divider, &words, px);
    }

    /// Each side's words: with an A, what tells it from the other side (and a preview's
    /// state); without one, B is every setting of the frame shown, concept first.
    fn sides(&self, job: Option<&Job<'_, L>>) -> Sides {
        let Some((_, b_setup, b_pass)) = self.shown() else {
            return Sides {
                a: String::new(),
                b: String::new(),
            };
        };
        let b_state = self.pass_words(b_pass, b_setup, job);
        match (&self.ab.a, &self.a_setup) {
            (Some(a), Some(a_setup)) => {
                let a_state = match a.pass {
                    Pass::Full => String::new(),
                    _ => " (preview)".to_string(),
                };
                Sides {
                    a: format!("A: {}{a_state}", a_setup.words_against(b_setup)),
                    b: format!("B: {}{b_state}", b_setup.words_against(a_setup)),
                }
            }
            _ => Sides {
                a: String::new(),
                b: by_interest(&b_setup.switches, &self.opened_with)
                    .0
                    .join(", "),
            },
        }
    }

    /// " (preview, 37 %)" for a preview of the render running (how much of its full frame
    /// is done), " (preview)" for one whose render was given up, "" for a full frame: short,
    /// for a label the room reads. [`Self::pass_details`] says the rest.
    fn pass_words(&self, pass: Pass, setup: &Setup<L>, job: Option<&Job<'_, L>>) -> String {
        if pass == Pass::Full {
            return String::new();
        }
        match self.progress(setup, job) {
            Some(percent) => format!(" (preview, {percent} %)"),
            None => " (preview)".to_string(),
        }
    }

    /// "preview 1 spp, full frame 37 %": which preview, and how far the render has come.
    fn pass_details(
        &self,
        pass: Pass,
        setup: &Setup<L>,
        job: Option<&Job<'_, L>>,
    ) -> Option<String> {
        let preview = pass.describe()?;
        Some(match self.progress(setup, job) {
            Some(percent) => format!("{preview}, full frame {percent} %"),
            None => preview,
        })
    }

    /// How much of `setup`'s full frame is done, in percent, while `job` renders it.
    fn progress(&self, setup: &Setup<L>, job: Option<&Job<'_, L>>) -> Option<u32> {
        job.filter(|job| job.setup.label(Pass::Full) == setup.label(Pass::Full))
            .map(|job| job.watch.percent_done(self.settings))
    }

    /// The strip's words for what is on screen now.
    fn hud(&self, job: Option<&Job<'_, L>>) -> Hud {
        let Some((frame, b_setup, b_pass)) = self.shown() else {
            return Hud {
                shown: vec!["no frame yet".to_string()],
                separator: " | ",
                ..Hud::default()
            };
        };
        let view = self.ab.effective_view(frame);
        let (shown, separator) = self.first_line(view, b_setup, b_pass, job);
        let details = self.details(view, frame, b_setup, b_pass, job);
        let cursor = self
            .screen
            .cursor
            .and_then(|(x, y)| cursor_words(&self.ab, frame, x, y));
        Hud {
            shown,
            separator,
            cursor,
            details,
        }
    }

    /// The strip's first line, as parts and how they are joined: what the picture shows.
    fn first_line(
        &self,
        view: View,
        b_setup: &Setup<L>,
        b_pass: Pass,
        job: Option<&Job<'_, L>>,
    ) -> (Vec<String>, &'static str) {
        let sides = self.sides(job);
        match (&self.ab.a, view) {
            (None, _) => {
                let (mut settings, _) = by_interest(&b_setup.switches, &self.opened_with);
                let state = self.pass_words(b_pass, b_setup, job);
                if let Some(first) = settings.first_mut() {
                    first.push_str(&state);
                }
                (settings, ", ")
            }
            (Some(_), View::B) => (vec![format!("showing {}", sides.b), sides.a], " | "),
            (Some(_), View::A) => (vec![format!("showing {}", sides.a), sides.b], " | "),
            (Some(_), View::Split) => (
                vec![format!("left {}", sides.a), format!("right {}", sides.b)],
                " | ",
            ),
            (Some(_), View::Heat) => (vec![format!("|A-B| of {}", sides.a), sides.b], " | "),
        }
    }

    /// The strip's second line but for the cursor: notes, the preview's progress, the cost
    /// of the frame shown, the heat-map's maximum, the divider, camera, exposure, what is
    /// rendering next, and the help key.
    fn details(
        &self,
        view: View,
        frame: &Frame,
        b_setup: &Setup<L>,
        b_pass: Pass,
        job: Option<&Job<'_, L>>,
    ) -> Vec<String> {
        let mut details = Vec::new();
        details.extend(self.screen.note.clone());
        if let Some(preview) = self.pass_details(b_pass, b_setup, job) {
            details.push(match &self.ab.a {
                Some(_) => format!("B {preview}"),
                None => preview,
            });
        }
        if let Some(why) = self.refused.as_ref().filter(|_| job.is_none()) {
            details.push(why.clone());
        }
        let cost_of = |frame: &Frame| {
            format!(
                "{:.0} ms, {:.1} Mrays/s",
                frame.seconds * 1e3,
                frame.mrays_per_second()
            )
        };
        match (view, &self.ab.a) {
            (View::A, Some(a)) => details.push(format!("A {}", cost_of(&a.frame))),
            (View::B, None) => details.push(cost_of(frame)),
            _ => details.push(format!("B {}", cost_of(frame))),
        }
        // As the picture was last composed (the strip is drawn again more often than it).
        let (note, heat_max) = &self.screen.note_and_max;
        details.extend(note.clone());
        if view == View::Heat {
            details.push(match heat_max {
                Some(max) => format!(
                    "{} ({:.3} in linear radiance)",
                    crate::compare::heat_legend_words(max.levels),
                    max.linear
                ),
                None => "|A-B| max: once both frames are final".to_string(),
            });
        }
        if view == View::Split {
            details.push(format!("divider at x {}", self.ab.divider));
        }
        details.extend(b_setup.orbit.describe());
        details.push(exposure_words(self.exposure));
        if self.show_acne {
            details.push("acne shown".to_string());
        }
        if let Some(job) = job {
            let next = job.setup.words_against(b_setup);
            if job.setup.label(Pass::Full) != b_setup.label(Pass::Full) {
                details.push(format!("rendering {next}..."));
            }
        }
        if self.screen.magnifier {
            details.push("magnifier on".to_string());
        }
        details.push(
            if self.screen.help {
                "H: hide the keys"
            } else {
                "H: keys"
            }
            .to_string(),
        );
        details
    }

    /// The title: the lesson, what the picture shows in short, and the strip's details
    /// (without the cursor, which moves too often for a title).
    fn title(&self, hud: &Hud) -> String {
        let shown = match (&self.ab.a, self.shown()) {
            // Without an A, the concept's settings and those changed since the window opened
            // say what is shown (the strip has them all).
            (None, Some((_, setup, _))) => {
                let (_, named) = by_interest(&setup.switches, &self.opened_with);
                let named = named.max(1).min(hud.shown.len());
                hud.shown[..named].join(hud.separator)
            }
            (None, None) => hud.shown.join(hud.separator),
            (Some(_), _) => hud.shown.join(hud.separator),
        };
        let details: Vec<&str> = hud
            .details
            .iter()
            .map(String::as_str)
            .filter(|d| *d != "H: keys")
            .collect();
        format!("{} | {shown} | {}", L::NAME, details.join(" | "))
    }

    /// What lies over the picture: a click's words, the magnifier, the help.
    fn draw_overlays(&self, picture: &mut RgbImage) {
        let px = self.layout.px;
        if let Some(lines) = &self.screen.inspected {
            let max_lines = (picture.height() / line_height(px)).saturating_sub(1) as usize;
            let room = picture.width().saturating_sub(2 * px);
            let lines: Vec<String> = lines
                .iter()
                .take(max_lines.max(1))
                .map(|line| super::text::cut(line, room, px))
                .collect();
            // Under the corner label, which stays readable.
            panel(picture, &lines, px / 2, 2 * px, px);
        }
        if self.screen.magnifier
            && let (Some((x, y)), Some((frame, _, _))) = (self.screen.cursor, self.shown())
        {
            super::magnifier::draw(self, picture, frame, (x, y));
        }
        if self.screen.help {
            help_overlay(picture, &help_panel_lines::<L>(), px);
        }
    }
}

/// The keys over the picture, in up to [`HELP_COLUMNS`] columns, every key listed: in
/// letters of `px` where the picture holds them all at that size, else the largest size that
/// does (down to [`HELP_MIN_PX`]; a small window shows fewer then). A line too long for its
/// column is cut with "..."; H's lines on stderr have them whole.
fn help_overlay(picture: &mut RgbImage, lines: &[String], px: u32) {
    let (width, height) = picture.dimensions();
    let rows = |size: u32| (height.saturating_sub(size / 2) / line_height(size)).max(1) as usize;
    // The largest size, and the fewest columns at it, that list every key.
    let (size, columns) = (1..=HELP_COLUMNS)
        .filter_map(|columns| {
            (HELP_MIN_PX..=px)
                .rev()
                .find(|&size| rows(size) * columns >= lines.len())
                .map(|size| (size, columns))
        })
        .max_by_key(|&(size, columns)| (size, std::cmp::Reverse(columns)))
        .unwrap_or((HELP_MIN_PX, HELP_COLUMNS));
    let per_column = rows(size);
    let column_width = width / columns as u32;
    for (i, column) in lines.chunks(per_column).take(columns).enumerate() {
        let cut: Vec<String> = column
            .iter()
            .map(|line| super::text::cut(line, column_width.saturating_sub(size), size))
            .collect();
        panel(picture, &cut, i as u32 * column_width, 0, size);
    }
}

/// The most columns the help is laid out in.
const HELP_COLUMNS: usize = 3;

/// The smallest letters the help shrinks to, in a window too small for the rule's size.
const HELP_MIN_PX: u32 = 8;

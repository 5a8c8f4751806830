//! docs/scenes.md documents every scene key. The keys come from the code, not from a list
//! here: the scene structs refuse unknown keys (`deny_unknown_fields`), and their error names
//! the keys they expect ("unknown field `zz_not_a_key`, expected one of `a`, `b`"), so a key
//! injected into each table of a valid scene lists that table's keys. An unknown value of a
//! tagged enum (`type`, `method`) or of a value enum (`heat.solver`) lists the variants the
//! same way. Every table of every scene under scenes/ and of every complete example in
//! docs/scenes.md is walked; a key must be a table row (`| \`key\` | ...`) in the section of
//! its top-level table (`## \`[pressure]\``, up to the next `## ` heading), and the keys of a
//! tagged variant also in its `### ` subsection (the heading names `type = "box"`). Every
//! variant of a tagged enum must occur in some walked scene, so that its keys are checked.
//! Scenes are only parsed and resolved (`scene::load`): no GPU.

use smelt::scene::{self, Scene};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

const MANUAL: &str = "docs/scenes.md";
/// The key injected into a table, and the value injected into a string.
const KEY: &str = "zz_not_a_key";
const VARIANT: &str = "zz_not_a_variant";

/// One step of a path into a scene: a table key or an index into an array of tables.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// `fluid[0].shape`, as the scene errors name keys.
fn dotted(path: &[Step]) -> String {
    let mut s = String::new();
    for step in path {
        match step {
            Step::Key(k) if s.is_empty() => s.push_str(k),
            Step::Key(k) => s.push_str(&format!(".{k}")),
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// `fluid.shape`: the path without indices, one name for the same key of every element.
fn pattern(path: &[Step]) -> String {
    let keys: Vec<&str> = path
        .iter()
        .filter_map(|s| match s {
            Step::Key(k) => Some(k.as_str()),
            Step::Index(_) => None,
        })
        .collect();
    keys.join(".")
}

fn child(path: &[Step], key: &str) -> Vec<Step> {
    let mut p = path.to_vec();
    p.push(Step::Key(key.into()));
    p
}

fn value_at<'a>(value: &'a mut toml::Value, path: &[Step]) -> &'a mut toml::Value {
    path.iter().fold(value, |v, step| match step {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// The scene with `edit` applied to the table at `path`.
fn edited(root: &toml::Table, path: &[Step], edit: impl FnOnce(&mut toml::Table)) -> toml::Table {
    let mut value = toml::Value::Table(root.clone());
    edit(value_at(&mut value, path).as_table_mut().expect("a table"));
    match value {
        toml::Value::Table(t) => t,
        _ => unreachable!(),
    }
}

fn table(entries: &[(&str, toml::Value)]) -> toml::Value {
    toml::Value::Table(
        entries
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
    )
}

/// The backquoted names in `text`.
fn backquoted(text: &str) -> Vec<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The keys a table expects, from the error of the key injected into it; None where the error
/// is another.
fn expected_fields(error: &str) -> Option<Vec<String>> {
    let marker = format!("unknown field `{KEY}`");
    let rest = &error[error.find(&marker)? + marker.len()..];
    Some(backquoted(rest))
}

/// The variants an enum accepts, from the error of the value injected into it: serde's enums
/// ("unknown variant `x`, expected one of `a`, `b`"), the method registry ("no method `x`;
/// known: a, b") and the checks of named options ("must be \"a\" or \"b\" (got \"x\")").
/// The bool is true for the registry: a method, whose table is that method's settings.
fn variants(error: &str) -> Option<(Vec<String>, bool)> {
    let serde = format!("unknown variant `{VARIANT}`, expected");
    if let Some(k) = error.find(&serde) {
        return Some((backquoted(&error[k + serde.len()..]), false));
    }
    let registry = format!("no method `{VARIANT}`; known: ");
    if let Some(k) = error.find(&registry) {
        let names = error[k + registry.len()..].split(", ");
        return Some((names.map(|n| n.trim().to_string()).collect(), true));
    }
    let got = format!("(got \"{VARIANT}\")");
    let end = error.find(&got)?;
    let start = error[..end].rfind("must be ")? + "must be ".len();
    let quoted = error[start..end].split('"').skip(1).step_by(2);
    Some((quoted.map(str::to_string).collect(), false))
}

/// The manual split into its `## ` sections (heading without backquotes: `[pressure]`).
struct Manual {
    sections: Vec<(String, String)>,
}

impl Manual {
    fn new(text: &str) -> Manual {
        let mut sections: Vec<(String, String)> = Vec::new();
        for line in text.lines() {
            if let Some(heading) = line.strip_prefix("## ") {
                sections.push((heading.replace('`', "").trim().to_string(), String::new()));
            } else if let Some((_, body)) = sections.last_mut() {
                body.push_str(line);
                body.push('\n');
            }
        }
        Manual { sections }
    }

    fn section(&self, name: &str) -> Option<&str> {
        self.sections
            .iter()
            .find(|(h, _)| h == name)
            .map(|(_, b)| b.as_str())
    }

    /// The `### ` subsection of `section` whose heading contains `needle`: (heading, body).
    fn subsection(&self, section: &str, needle: &str) -> Option<(String, String)> {
        let body = self.section(section)?;
        let mut found: Option<(String, String)> = None;
        for line in body.lines() {
            if let Some(heading) = line.strip_prefix("### ") {
                if found.is_some() {
                    break;
                }
                if heading.contains(needle) {
                    found = Some((heading.replace('`', ""), String::new()));
                }
            } else if let Some((_, b)) = found.as_mut() {
                b.push_str(line);
                b.push('\n');
            }
        }
        found
    }
}

/// Whether `text` has a table row for `key`: a line whose first cell is `` `key` ``.
fn has_row(text: &str, key: &str) -> bool {
    let cell = format!("`{key}`");
    text.lines().any(|line| {
        let line = line.trim();
        line.starts_with('|') && line.split('|').nth(1).map(str::trim) == Some(cell.as_str())
    })
}

/// What a top-level key holds, which decides where it is documented (in this order where
/// scenes differ).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    /// A table of named tables: section `[key.NAME]`.
    Map,
    /// An array of tables: section `[[key]]`.
    Array,
    /// A table: section `[key]`.
    Table,
    /// A value: a row of section `Top level`.
    Value,
}

/// `materials` is a map from names the scene chooses to materials (a BTreeMap), not a
/// struct: a key injected into it is taken as a material's name, so its error lists no keys.
/// Its values are walked instead, each in section `[materials.NAME]`.
const MAPS: &[&str] = &["materials"];

/// The scenes walked so far: what they showed, and what is missing from the manual.
struct Walk<'a> {
    manual: &'a Manual,
    /// Where the scenes are written for `scene::load`.
    dir: PathBuf,
    files: AtomicUsize,
    failures: BTreeSet<String>,
    /// The top-level keys, and per key what it held in the scenes.
    top_level: Vec<String>,
    root: BTreeMap<String, BTreeSet<Kind>>,
    /// Per tagged enum or method (section, `fluid.shape.type`): its variants, and those that
    /// some scene uses.
    tagged: BTreeMap<(String, String), Vec<String>>,
    used: BTreeSet<(String, String, String)>,
    /// How many value enums and keys were checked: a check that the error texts are still
    /// understood.
    value_enums: usize,
    keys_checked: usize,
}

impl Walk<'_> {
    fn new(manual: &Manual, dir: PathBuf) -> Walk<'_> {
        Walk {
            manual,
            dir,
            files: AtomicUsize::new(0),
            failures: BTreeSet::new(),
            top_level: Vec::new(),
            root: BTreeMap::new(),
            tagged: BTreeMap::new(),
            used: BTreeSet::new(),
            value_enums: 0,
            keys_checked: 0,
        }
    }

    fn fail(&mut self, message: String) {
        self.failures.insert(message);
    }

    /// The error of the scene: parsed, and where parsing accepts it loaded as `smelt run`
    /// loads it, which also plans the schedule from the Setup (sim::schedule): a method's
    /// table such as `[viscosity]` is a toml::Table in the Scene, read by the method's own
    /// settings struct only there. None where the scene is accepted.
    fn refusal(&self, root: &toml::Table) -> Option<String> {
        if let Err(e) = toml::Value::Table(root.clone()).try_into::<Scene>() {
            return Some(e.message().to_string());
        }
        let n = self.files.fetch_add(1, Ordering::Relaxed);
        let file = self.dir.join(format!("probe{n}.toml"));
        std::fs::write(&file, toml::to_string(root).expect("a scene serialises")).unwrap();
        let result = scene::load(&file, &[]);
        let _ = std::fs::remove_file(&file);
        result.err().map(|e| e.to_string())
    }

    /// The section that documents the table at `path` (the root's own keys: "Top level").
    fn section_of(&self, root: &toml::Table, path: &[Step]) -> String {
        let Some(Step::Key(top)) = path.first() else {
            return "Top level".into();
        };
        if MAPS.contains(&top.as_str()) {
            format!("[{top}.NAME]")
        } else if root.get(top).is_some_and(|v| v.is_array()) {
            format!("[[{top}]]")
        } else {
            format!("[{top}]")
        }
    }

    fn require_row(&mut self, section: &str, key: &str) {
        self.keys_checked += 1;
        match self.manual.section(section) {
            None => self.fail(format!(
                "{MANUAL}: no section `{section}` (heading: ## `{section}`)"
            )),
            Some(body) if !has_row(body, key) => self.fail(format!(
                "{MANUAL}, section `{section}`: key `{key}` is not documented"
            )),
            Some(_) => {}
        }
    }

    fn require_quoted(&mut self, section: &str, key: &str, variant: &str) {
        let quoted = format!("\"{variant}\"");
        if !self
            .manual
            .section(section)
            .is_some_and(|b| b.contains(&quoted))
        {
            self.fail(format!(
                "{MANUAL}, section `{section}`: value {quoted} of `{key}` is not documented"
            ));
        }
    }

    /// A variant in use, `tag = "variant"` with the keys `fields`: it has a subsection in
    /// `section` with a row for each of its keys.
    fn require_variant(&mut self, section: &str, tag: &str, variant: &str, fields: &[String]) {
        let needle = format!("{tag} = \"{variant}\"");
        let Some((heading, body)) = self.manual.subsection(section, &needle) else {
            self.fail(format!(
                "{MANUAL}, section `{section}`: no `### ` subsection for `{needle}`"
            ));
            return;
        };
        for key in fields {
            if !has_row(&body, key) {
                self.fail(format!(
                    "{MANUAL}, section `{section}`, subsection `{heading}`: key `{key}` is not \
                     documented"
                ));
            }
        }
    }

    /// The variants of a tagged enum or method `key` (`fluid.shape.type`), each documented.
    fn record_tagged(&mut self, section: &str, key: &str, names: &[String]) {
        for v in names {
            self.require_quoted(section, key, v);
        }
        self.tagged
            .entry((section.to_string(), key.to_string()))
            .or_insert_with(|| names.to_vec());
    }

    fn value_enum(&mut self, section: &str, key: &str, names: &[String]) {
        self.value_enums += 1;
        for v in names {
            self.require_quoted(section, key, v);
        }
    }

    fn root_kind(&mut self, key: &str, kind: Kind) {
        self.root.entry(key.to_string()).or_default().insert(kind);
    }

    /// `key` of the table at `path` set to an unknown value: the enum's variants, if it is
    /// one (the bool: a method).
    fn probe_variants(
        &self,
        root: &toml::Table,
        path: &[Step],
        key: &str,
    ) -> Option<(Vec<String>, bool)> {
        let scene = edited(root, path, |t| {
            t.insert(key.into(), VARIANT.into());
        });
        variants(&self.refusal(&scene)?)
    }

    /// Walks one scene, which must load.
    fn scene(&mut self, label: &str, root: &toml::Table) {
        match self.refusal(root) {
            Some(e) => self.fail(format!("{label}: does not load: {e}")),
            None => self.table(label, root, &[]),
        }
    }

    /// The table at `path` of `root`: a valid scene, or one with tables added empty for keys
    /// it leaves out (their errors still come from the injected key or value: serde reads a
    /// table's keys before it reports the missing ones).
    fn table(&mut self, label: &str, root: &toml::Table, path: &[Step]) {
        let here = dotted(path);
        let injected = edited(root, path, |t| {
            t.insert(KEY.into(), 0.into());
        });
        let fields = match self.refusal(&injected) {
            Some(e) => match expected_fields(&e) {
                Some(fields) => fields,
                None => {
                    self.fail(format!(
                        "{label}: cannot learn the keys of `{here}` from the error of an unknown \
                         key: {e}"
                    ));
                    return;
                }
            },
            None => {
                self.fail(format!(
                    "{label}: the table `{here}` accepts the unknown key `{KEY}`, so nothing \
                     checks its keys"
                ));
                return;
            }
        };
        let section = self.section_of(root, path);
        let mut scene = toml::Value::Table(root.clone());
        let this = value_at(&mut scene, path)
            .as_table()
            .expect("a table")
            .clone();
        if path.is_empty() {
            // where the top-level keys belong is decided once all scenes are walked
            self.top_level = fields.clone();
        } else {
            for key in &fields {
                self.require_row(&section, key);
            }
        }
        // a key present but not expected is the tag of an internally tagged enum (`type`):
        // the variant's own keys do not include it
        for (tag, v) in &this {
            if fields.contains(tag) {
                continue;
            }
            match (v.as_str(), self.probe_variants(root, path, tag)) {
                (Some(variant), Some((names, _))) => {
                    let key = pattern(&child(path, tag));
                    self.require_row(&section, tag);
                    self.record_tagged(&section, &key, &names);
                    self.used
                        .insert((section.clone(), key, variant.to_string()));
                    self.require_variant(&section, tag, variant, &fields);
                }
                _ => self.fail(format!(
                    "{label}: `{here}.{tag}` is neither an expected key nor a tag"
                )),
            }
        }
        for key in &fields {
            match this.get(key) {
                Some(v) => self.present(label, root, path, key, v, &fields),
                None => self.absent(label, root, path, key),
            }
        }
    }

    /// A key that the scene sets: a table, tables or an enum are walked or probed.
    fn present(
        &mut self,
        label: &str,
        root: &toml::Table,
        path: &[Step],
        key: &str,
        v: &toml::Value,
        fields: &[String],
    ) {
        let sub = child(path, key);
        let tables = v
            .as_array()
            .filter(|a| !a.is_empty() && a.iter().all(|e| e.is_table()));
        if path.is_empty() {
            let kind = match (MAPS.contains(&key), v.is_table(), tables.is_some()) {
                (true, ..) => Kind::Map,
                (_, true, _) => Kind::Table,
                (_, _, true) => Kind::Array,
                _ => Kind::Value,
            };
            self.root_kind(key, kind);
            if kind == Kind::Map {
                self.map(label, root, key);
                return;
            }
        }
        if v.is_table() {
            self.table(label, root, &sub);
        } else if let Some(items) = tables {
            for i in 0..items.len() {
                let mut element = sub.clone();
                element.push(Step::Index(i));
                self.table(label, root, &element);
            }
        } else if let Some(current) = v.as_str() {
            let section = self.section_of(root, path);
            match self.probe_variants(root, path, key) {
                // a method: the rest of the table is its settings, in its subsection
                Some((names, true)) => {
                    let name = pattern(&sub);
                    self.record_tagged(&section, &name, &names);
                    self.used
                        .insert((section.clone(), name, current.to_string()));
                    self.require_variant(&section, key, current, fields);
                }
                Some((names, false)) => self.value_enum(&section, &pattern(&sub), &names),
                None => {}
            }
        }
    }

    /// A key that the table at `path` expects but the scene leaves out: an enum, a table or
    /// an array of tables shows itself when an unknown value, or a table with an unknown
    /// key, is put there.
    fn absent(&mut self, label: &str, root: &toml::Table, path: &[Step], key: &str) {
        let sub = child(path, key);
        if let Some((names, _)) = self.probe_variants(root, path, key) {
            let section = self.section_of(root, path);
            self.value_enum(&section, &pattern(&sub), &names);
            if path.is_empty() {
                self.root_kind(key, Kind::Value);
            }
            return;
        }
        for (array, kind) in [(false, Kind::Table), (true, Kind::Array)] {
            let with = |t: toml::Value| {
                let v = if array {
                    toml::Value::Array(vec![t])
                } else {
                    t
                };
                edited(root, path, |table| {
                    table.insert(key.into(), v);
                })
            };
            let Some(e) = self.refusal(&with(table(&[(KEY, 0.into())]))) else {
                continue;
            };
            let added = with(table(&[]));
            let mut element = sub.clone();
            if array {
                element.push(Step::Index(0));
            }
            if expected_fields(&e).is_some() {
                // a table of keys: walked, added empty
                if path.is_empty() {
                    self.root_kind(key, kind);
                }
                self.table(label, &added, &element);
                return;
            }
            // an internally tagged enum that this scene does not use: its tag and variants
            let missing = "missing field `";
            let Some(tag) = e
                .find(missing)
                .and_then(|k| e[k + missing.len()..].split('`').next())
            else {
                continue;
            };
            let probe = with(table(&[(tag, VARIANT.into())]));
            if let Some((names, _)) = self.refusal(&probe).as_deref().and_then(variants) {
                if path.is_empty() {
                    self.root_kind(key, kind);
                }
                let section = self.section_of(&added, &element);
                self.require_row(&section, tag);
                self.record_tagged(&section, &pattern(&child(&sub, tag)), &names);
                return;
            }
        }
    }

    /// A map's entries (`[materials.NAME]`), each walked as a table; where the scene has none,
    /// one added empty to learn the keys.
    fn map(&mut self, label: &str, root: &toml::Table, key: &str) {
        let injected = edited(root, &[], |t| {
            let m = t.entry(key).or_insert_with(|| table(&[]));
            m.as_table_mut()
                .expect("a table")
                .insert(KEY.into(), 0.into());
        });
        if let Some(fields) = self.refusal(&injected).as_deref().and_then(expected_fields) {
            self.fail(format!(
                "{label}: `{key}` expects the keys {fields:?}: it is a table of its own, not a \
                 map of names; take it out of MAPS"
            ));
            return;
        }
        let names: Vec<String> = root
            .get(key)
            .and_then(|m| m.as_table())
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default();
        if names.is_empty() {
            let added = edited(root, &[], |t| {
                t.insert(key.into(), table(&[("zz_name", table(&[]))]));
            });
            let path = [Step::Key(key.into()), Step::Key("zz_name".into())];
            self.table(label, &added, &path);
        }
        for name in names {
            self.table(label, root, &[Step::Key(key.into()), Step::Key(name)]);
        }
    }

    /// After all scenes: the top-level keys in their places, and every variant of a tagged
    /// enum or method used by some scene, so that its keys were checked.
    fn finish(&mut self) {
        for key in self.top_level.clone() {
            let kind = self.root.get(&key).and_then(|k| k.first().copied());
            let section = match kind {
                Some(Kind::Value) => {
                    self.require_row("Top level", &key);
                    continue;
                }
                Some(Kind::Map) => format!("[{key}.NAME]"),
                Some(Kind::Array) => format!("[[{key}]]"),
                Some(Kind::Table) => format!("[{key}]"),
                None => {
                    self.fail(format!(
                        "{MANUAL}: top-level key `{key}` is in no scene the test walks, so where \
                         it belongs is unknown: use it in a complete example"
                    ));
                    continue;
                }
            };
            if self.manual.section(&section).is_none() {
                self.fail(format!(
                    "{MANUAL}: top-level key `{key}` has no section `{section}` (heading: ## \
                     `{section}`)"
                ));
            }
        }
        for ((section, key), names) in std::mem::take(&mut self.tagged) {
            for v in names {
                // "none" chooses no method: it has no settings, nothing reads its table
                if v == "none" && key.ends_with(".method") {
                    continue;
                }
                if !self
                    .used
                    .contains(&(section.clone(), key.clone(), v.clone()))
                {
                    self.fail(format!(
                        "{MANUAL}, section `{section}`: `{key} = \"{v}\"` occurs in no scene the \
                         test walks (scenes/, the complete examples in {MANUAL}), so its keys are \
                         not checked: use it in one"
                    ));
                }
            }
        }
    }
}

/// The scene files under `dir`, recursively (not the sweep files).
fn scene_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        // a sweep file (its axes) is no scene: docs/commands.md documents it
        let sweep = || std::fs::read_to_string(&path).is_ok_and(|t| t.contains("[[axis]]"));
        if path.is_dir() {
            scene_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") && !sweep() {
            out.push(path);
        }
    }
}

/// The ```toml blocks of the manual that are whole scenes (they set `dimension`), with the
/// line they start on; a block that sets it but is no TOML is an error.
fn complete_examples(text: &str) -> Vec<(usize, Result<toml::Table, String>)> {
    let mut out = Vec::new();
    let mut block: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        match block.as_mut() {
            None if line.trim() == "```toml" => block = Some((n + 2, String::new())),
            None => {}
            Some(_) if line.trim() == "```" => {
                let (first, body) = block.take().expect("a block");
                let whole = body
                    .lines()
                    .any(|l| l.trim_start().starts_with("dimension"));
                match toml::from_str::<toml::Table>(&body) {
                    Ok(t) if t.contains_key("dimension") => out.push((first, Ok(t))),
                    Err(e) if whole => out.push((first, Err(e.to_string()))),
                    _ => {}
                }
            }
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
        }
    }
    out
}

#[test]
fn every_scene_key_is_documented() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(repo.join(MANUAL)).unwrap();
    let manual = Manual::new(&text);
    let dir = std::env::temp_dir().join(format!("smelt-test-{}-docs", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut walk = Walk::new(&manual, dir.clone());
    let mut files = Vec::new();
    scene_files(&repo.join("scenes"), &mut files);
    files.sort();
    for file in files {
        let label = file.strip_prefix(repo).unwrap().display().to_string();
        let root = toml::from_str(&std::fs::read_to_string(&file).unwrap())
            .unwrap_or_else(|e| panic!("{label}: {e}"));
        walk.scene(&label, &root);
    }
    let examples = complete_examples(&text);
    assert!(!examples.is_empty(), "{MANUAL} has no complete example");
    for (line, example) in examples {
        let label = format!("{MANUAL}, the example at line {line}");
        match example {
            Ok(root) => walk.scene(&label, &root),
            Err(e) => walk.fail(format!("{label}: {e}")),
        }
    }
    walk.finish();
    let _ = std::fs::remove_dir_all(&dir);
    // the error texts were understood: tagged enums, value enums and many keys were found
    assert!(
        walk.used.len() >= 5 && walk.value_enums >= 5 && walk.keys_checked >= 50,
        "the walk found {} tagged variants in use, {} value enums and {} keys: are the error \
         texts still \"unknown field `x`, expected ...\" and \"unknown variant `x`, expected \
         ...\"?",
        walk.used.len(),
        walk.value_enums,
        walk.keys_checked
    );
    assert!(
        walk.failures.is_empty(),
        "{MANUAL} misses what the scene format has ({}):\n{}",
        walk.failures.len(),
        walk.failures.iter().cloned().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn error_texts_are_read() {
    let fields =
        expected_fields("unknown field `zz_not_a_key`, expected one of `min`, `max`, `periodic`");
    assert_eq!(fields.unwrap(), ["min", "max", "periodic"]);
    assert_eq!(
        expected_fields("unknown field `zz_not_a_key`, expected `enabled`").unwrap(),
        ["enabled"]
    );
    assert_eq!(
        variants("unknown variant `zz_not_a_variant`, expected `explicit` or `implicit`"),
        Some((vec!["explicit".into(), "implicit".into()], false))
    );
    assert_eq!(
        variants("f.toml: key `viscosity.method`: no method `zz_not_a_variant`; known: none, a"),
        Some((vec!["none".into(), "a".into()], true))
    );
    assert_eq!(
        variants("key `v.form`: must be \"implicit\" or \"explicit\" (got \"zz_not_a_variant\")"),
        Some((vec!["implicit".into(), "explicit".into()], false))
    );
}

//! The tree of named groups and the matching of group paths.
//!
//! Every generator, instance and `group` statement adds a node whose path is
//! a list of [`Key`]s: `cilia.up[3].root` is `[cilia, up, [3], root]`. A
//! particle added to a node also joins every ancestor, so `cilia` holds every
//! cilium particle and the root node holds them all.
//!
//! A pattern's name segment looks through indexed levels: `cilia.up.root`
//! and `cilia.*.root` both match `cilia.up[3].root`. That is what lets a
//! sensor read `cilia.*.root` without listing the eleven instances.

use std::fmt;

/// One level of a group path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Key {
    /// `.name`
    Name(String),
    /// `[i]`
    Index(i64),
}

/// One level of a pattern.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PatKey {
    /// A name.
    Name(String),
    /// `*`: any name.
    AnyName,
    /// `[i]`
    Index(i64),
    /// `[*]`
    AnyIndex,
}

impl PatKey {
    /// The pattern that matches exactly `k`.
    pub fn of(k: &Key) -> PatKey {
        match k {
            Key::Name(n) => PatKey::Name(n.clone()),
            Key::Index(i) => PatKey::Index(*i),
        }
    }
}

/// Writes a path as it is written in a scene.
pub struct PathDisplay<'a>(pub &'a [Key]);

impl fmt::Display for PathDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, k) in self.0.iter().enumerate() {
            match k {
                Key::Name(n) if i == 0 => write!(f, "{n}")?,
                Key::Name(n) => write!(f, ".{n}")?,
                Key::Index(j) => write!(f, "[{j}]")?,
            }
        }
        Ok(())
    }
}

/// Whether `pattern` matches `path` exactly (see the module docs for how
/// names look through indices).
pub fn matches(pattern: &[PatKey], path: &[Key]) -> bool {
    match (pattern.first(), path.first()) {
        (None, None) => true,
        (None, Some(_)) => false,
        (Some(_), None) => false,
        (Some(p), Some(k)) => {
            let here = match (p, k) {
                (PatKey::Name(a), Key::Name(b)) => a == b,
                (PatKey::AnyName, Key::Name(_)) => true,
                (PatKey::Index(a), Key::Index(b)) => a == b,
                (PatKey::AnyIndex, Key::Index(_)) => true,
                _ => false,
            };
            if here && matches(&pattern[1..], &path[1..]) {
                return true;
            }
            // A name looks through an indexed level.
            matches!(p, PatKey::Name(_) | PatKey::AnyName)
                && matches!(k, Key::Index(_))
                && matches(pattern, &path[1..])
        }
    }
}

/// Paths held as a trie, so that the paths a pattern matches are found by
/// walking the levels the pattern can reach instead of testing every path:
/// a lookup costs the size of the matched part of the tree, not of the
/// whole tree. Each path carries the ids it was inserted with.
#[derive(Debug, Clone, Default)]
pub struct PathIndex {
    levels: Vec<Level>,
}

#[derive(Debug, Clone, Default)]
struct Level {
    names: std::collections::HashMap<String, usize>,
    indices: std::collections::HashMap<i64, usize>,
    ids: Vec<usize>,
}

impl PathIndex {
    /// Record `id` under `path`.
    pub fn insert(&mut self, path: &[Key], id: usize) {
        if self.levels.is_empty() {
            self.levels.push(Level::default());
        }
        let mut at = 0;
        for k in path {
            let next = match k {
                Key::Name(n) => self.levels[at].names.get(n),
                Key::Index(i) => self.levels[at].indices.get(i),
            };
            at = match next {
                Some(&n) => n,
                None => {
                    let n = self.levels.len();
                    self.levels.push(Level::default());
                    match k {
                        Key::Name(s) => self.levels[at].names.insert(s.clone(), n),
                        Key::Index(i) => self.levels[at].indices.insert(*i, n),
                    };
                    n
                }
            };
        }
        self.levels[at].ids.push(id);
    }

    /// The ids of every path `pattern` [`matches`], ascending, each once.
    pub fn matching(&self, pattern: &[PatKey]) -> Vec<usize> {
        let mut out = Vec::new();
        if self.levels.is_empty() {
            return out;
        }
        // (level, how much of the pattern is matched): a name looks through
        // an indexed level without using up its key. A level is reached by
        // one path of the trie, with one position in the pattern, so no
        // state is visited twice. An explicit stack: paths may be deep.
        let mut todo = vec![(0usize, 0usize)];
        while let Some((at, i)) = todo.pop() {
            let level = &self.levels[at];
            let Some(p) = pattern.get(i) else {
                out.extend_from_slice(&level.ids);
                continue;
            };
            match p {
                PatKey::Name(n) => {
                    if let Some(&c) = level.names.get(n) {
                        todo.push((c, i + 1));
                    }
                    todo.extend(level.indices.values().map(|&c| (c, i)));
                }
                PatKey::AnyName => {
                    todo.extend(level.names.values().map(|&c| (c, i + 1)));
                    todo.extend(level.indices.values().map(|&c| (c, i)));
                }
                PatKey::Index(j) => {
                    if let Some(&c) = level.indices.get(j) {
                        todo.push((c, i + 1));
                    }
                }
                PatKey::AnyIndex => todo.extend(level.indices.values().map(|&c| (c, i + 1))),
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// A node of the group tree.
#[derive(Debug, Clone)]
pub struct Node {
    /// Full path.
    pub path: Vec<Key>,
    /// Particles, in the order they were added.
    pub members: Vec<u32>,
    /// Whether a generator made this node (its members can be indexed).
    pub leaf: bool,
}

/// All groups of a scene.
#[derive(Debug, Clone, Default)]
pub struct GroupTree {
    nodes: Vec<Node>,
    index: std::collections::HashMap<Vec<Key>, usize>,
    /// The nodes' paths, for [`Self::select`].
    trie: PathIndex,
}

impl GroupTree {
    /// A tree holding only the root (every particle).
    pub fn new() -> GroupTree {
        GroupTree {
            nodes: vec![Node {
                path: vec![],
                members: vec![],
                leaf: false,
            }],
            index: std::iter::once((vec![], 0)).collect(),
            trie: PathIndex::default(),
        }
    }

    /// The node with this exact path, created with its ancestors if missing.
    pub fn ensure(&mut self, path: &[Key]) -> usize {
        if let Some(i) = self.find(path) {
            return i;
        }
        if !path.is_empty() {
            self.ensure(&path[..path.len() - 1]);
        }
        self.nodes.push(Node {
            path: path.to_vec(),
            members: vec![],
            leaf: false,
        });
        let i = self.nodes.len() - 1;
        self.index.insert(path.to_vec(), i);
        self.trie.insert(path, i);
        i
    }

    /// The node with this exact path.
    pub fn find(&self, path: &[Key]) -> Option<usize> {
        self.index.get(path).copied()
    }

    /// Whether a node with this exact path exists.
    pub fn exists(&self, path: &[Key]) -> bool {
        self.find(path).is_some()
    }

    /// Add particles to the node at `path` and to each of its ancestors.
    pub fn add(&mut self, path: &[Key], members: &[u32], leaf: bool) {
        let node = self.ensure(path);
        self.nodes[node].leaf |= leaf;
        for depth in 0..=path.len() {
            if let Some(i) = self.find(&path[..depth]) {
                self.nodes[i].members.extend_from_slice(members);
            }
        }
    }

    /// Define a node with exactly these members (a `group x = …` selection);
    /// ancestors already hold them.
    pub fn define(&mut self, path: &[Key], members: Vec<u32>) {
        let i = self.ensure(path);
        self.nodes[i].members = members;
        self.nodes[i].leaf = true;
    }

    /// Nodes matching the pattern, in creation order.
    pub fn select(&self, pattern: &[PatKey]) -> Vec<&Node> {
        self.trie
            .matching(pattern)
            .into_iter()
            .map(|i| &self.nodes[i])
            .filter(|n| !n.path.is_empty())
            .collect()
    }

    /// Every node but the root.
    pub fn nodes(&self) -> impl Iterator<Item = &Node> {
        self.nodes.iter().skip(1)
    }

    /// Names of the children of the nodes under `prefix`, for suggestions.
    pub fn child_names(&self, prefix: &[Key]) -> Vec<String> {
        let mut names: Vec<String> = self
            .nodes
            .iter()
            .filter(|n| n.path.len() > prefix.len() && n.path.starts_with(prefix))
            .filter_map(|n| match &n.path[prefix.len()] {
                Key::Name(s) => Some(s.clone()),
                Key::Index(_) => None,
            })
            .collect();
        names.sort();
        names.dedup();
        names
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(s: &[&str]) -> Vec<Key> {
        s.iter()
            .map(|x| match x.parse::<i64>() {
                Ok(i) => Key::Index(i),
                Err(_) => Key::Name(x.to_string()),
            })
            .collect()
    }

    fn pat(s: &[&str]) -> Vec<PatKey> {
        s.iter()
            .map(|x| match *x {
                "*" => PatKey::AnyName,
                "[*]" => PatKey::AnyIndex,
                x => match x.parse::<i64>() {
                    Ok(i) => PatKey::Index(i),
                    Err(_) => PatKey::Name(x.to_string()),
                },
            })
            .collect()
    }

    #[test]
    fn names_look_through_indices() {
        let p = path(&["cilia", "up", "3", "root"]);
        assert!(matches(&pat(&["cilia", "up", "3", "root"]), &p));
        assert!(matches(&pat(&["cilia", "up", "root"]), &p));
        assert!(matches(&pat(&["cilia", "*", "root"]), &p));
        assert!(matches(&pat(&["cilia", "up", "[*]", "root"]), &p));
        assert!(!matches(&pat(&["cilia", "root"]), &p));
        assert!(!matches(&pat(&["cilia", "up"]), &p));
        assert!(!matches(&pat(&["cilia", "up", "2", "root"]), &p));
    }

    #[test]
    fn members_join_ancestors() {
        let mut t = GroupTree::new();
        t.add(&path(&["cilia", "up", "0", "root"]), &[7], true);
        t.add(&path(&["cilia", "down", "0", "root"]), &[9], true);
        let cilia = t.find(&path(&["cilia"])).unwrap();
        assert_eq!(t.nodes[cilia].members, vec![7, 9]);
        let roots: Vec<u32> = t
            .select(&pat(&["cilia", "*", "root"]))
            .iter()
            .flat_map(|n| n.members.clone())
            .collect();
        assert_eq!(roots, vec![7, 9]);
    }

    #[test]
    fn the_index_finds_what_matching_every_path_finds() {
        let paths: Vec<Vec<Key>> = [
            &["a"][..],
            &["a", "0"],
            &["a", "0", "b"],
            &["a", "1", "b"],
            &["a", "1", "2", "b"],
            &["a", "b"],
            &["c", "a", "b"],
            &["0", "a"],
            &["b"],
        ]
        .iter()
        .map(|p| path(p))
        .collect();
        let mut index = PathIndex::default();
        for (i, p) in paths.iter().enumerate() {
            index.insert(p, i);
        }
        let patterns = [
            &["a"][..],
            &["a", "b"],
            &["a", "*"],
            &["*", "b"],
            &["a", "[*]", "b"],
            &["a", "1", "b"],
            &["a", "[*]"],
            &["*"],
            &["[*]", "a"],
            &["a", "1"],
            &["b"],
            &["c", "b"],
            &[],
        ];
        for pt in patterns {
            let pt = pat(pt);
            let want: Vec<usize> = (0..paths.len())
                .filter(|&i| matches(&pt, &paths[i]))
                .collect();
            assert_eq!(index.matching(&pt), want, "{pt:?}");
        }
    }
}

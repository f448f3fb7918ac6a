//! The link tree of a URDF: which links are valid bases and tips, the path between two links,
//! and the default chain.
//!
//! A *valid tip* below a base is any link whose path from the base has at least one degree of
//! freedom (a movable joint that is not a mimic) and no floating, planar or spherical joint;
//! leaves hanging off by fixed joints (`tool0`, `*_tcp`) are valid tips.
//!
//! The default tip is the leaf (on a path without floating, planar or spherical joints) with
//! the most movable joints (mimic joints included) between it and the base. When several leaves tie (UR's `ee_link` and `tool0`, a gripper's two fingers, two
//! arms), the command line refuses and lists them ([`TipPolicy::Strict`]); the app picks one by
//! [`TipPolicy::Lenient`]'s rule and says which others there were:
//! 1. a conventional tool frame among them, by the first matching name ending in
//!    [`TOOL_FRAME_NAMES`] (`tool0` before `tcp`, …), ties by name;
//! 2. otherwise the first by name, moved up to the link where it branches off from the nearest
//!    other tied leaf, when that link has at least one degree of freedom (two fingers → their
//!    hand; two feet of a walking robot branch at the body, so a foot stays the tip), and from
//!    that link down to a conventional tool frame fixed to it, if one is (Franka's
//!    `panda_hand` → `panda_hand_tcp`).

use std::collections::HashMap;

use super::model::{JointType, UrdfModel};
use crate::robots::RobotError;

/// Name endings of conventional tool frames, most preferred first (REP 199's `tool0`, then the
/// common TCP, flange and end-effector names).
pub const TOOL_FRAME_NAMES: [&str; 8] = ["tool0", "tcp", "flange", "ee_link", "end_effector", "eef", "tool", "gripper"];

/// How an ambiguous default tip is handled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TipPolicy {
    /// Refuse, listing the candidates (scripts must not get a surprise chain).
    Strict,
    /// Pick one by the documented rule and report the alternatives.
    Lenient,
}

/// A valid tip below some base, with the degrees of freedom of its chain.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct TipInfo {
    /// The link's name.
    pub link: String,
    /// Degrees of freedom of the chain from the base to it.
    pub dofs: usize,
}

/// The default chain's tip and, when it was a choice among several, the others.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TipChoice {
    /// The tip link.
    pub tip: String,
    /// The tied leaves it was chosen from (empty when the tip was the only candidate).
    pub alternatives: Vec<String>,
}

/// The links and joints of a URDF as a tree, by index.
pub struct LinkTree<'a> {
    model: &'a UrdfModel,
    index: HashMap<&'a str, usize>,
    /// Per link: the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    /// Per link: the joints whose parent it is, in file order.
    child_joints: Vec<Vec<usize>>,
    root: usize,
}

fn list(names: impl IntoIterator<Item = String>, limit: usize) -> String {
    let names: Vec<String> = names.into_iter().collect();
    if names.len() > limit {
        format!("{}, … ({} in all)", names[..limit].join(", "), names.len())
    } else {
        names.join(", ")
    }
}

fn is_unsupported(kind: JointType) -> bool {
    matches!(kind, JointType::Floating | JointType::Planar | JointType::Spherical)
}

/// Rank of a link name among [`TOOL_FRAME_NAMES`] (lower is preferred; none: the list's length).
fn tool_frame_rank(name: &str) -> usize {
    let lower = name.to_ascii_lowercase();
    TOOL_FRAME_NAMES.iter().position(|ending| lower.ends_with(ending)).unwrap_or(TOOL_FRAME_NAMES.len())
}

impl<'a> LinkTree<'a> {
    /// The tree of `model`: link and joint names unique, every joint's links present, every link
    /// the child of at most one joint, exactly one root.
    pub fn new(model: &'a UrdfModel) -> Result<Self, RobotError> {
        let mut index = HashMap::with_capacity(model.links.len());
        for (i, link) in model.links.iter().enumerate() {
            if index.insert(link.name.as_str(), i).is_some() {
                return Err(RobotError::DuplicateName { kind: "link", name: link.name.clone() });
            }
        }
        let mut joint_names = std::collections::HashSet::with_capacity(model.joints.len());
        let mut parent_joint = vec![None; model.links.len()];
        let mut child_joints = vec![Vec::new(); model.links.len()];
        for (j, joint) in model.joints.iter().enumerate() {
            if !joint_names.insert(joint.name.as_str()) {
                return Err(RobotError::DuplicateName { kind: "joint", name: joint.name.clone() });
            }
            let find = |link: &str| {
                index
                    .get(link)
                    .copied()
                    .ok_or_else(|| RobotError::MissingLink { joint: joint.name.clone(), link: link.to_owned() })
            };
            let (parent, child) = (find(&joint.parent)?, find(&joint.child)?);
            if parent_joint[child].replace(j).is_some() {
                return Err(RobotError::MultipleParents { link: joint.child.clone() });
            }
            child_joints[parent].push(j);
        }
        let roots: Vec<usize> = (0..model.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        let [root] = roots.as_slice() else {
            let listed = if roots.is_empty() {
                " (the joints form a cycle)".to_owned()
            } else {
                format!(": {}", list(roots.iter().map(|&l| model.links[l].name.clone()), 10))
            };
            return Err(RobotError::Roots { count: roots.len(), roots: listed });
        };
        let tree = Self { model, index, parent_joint, child_joints, root: *root };
        // A cycle below the root leaves links unreachable (each still has one parent).
        let reachable = tree.below(tree.root).count();
        if reachable != model.links.len() {
            return Err(RobotError::Roots { count: 1, roots: " (some links form a cycle apart from it)".to_owned() });
        }
        Ok(tree)
    }

    /// The URDF model.
    pub fn model(&self) -> &'a UrdfModel {
        self.model
    }

    /// The root link's name.
    pub fn root(&self) -> &'a str {
        &self.model.links[self.root].name
    }

    /// The index of link `name`, or an error listing some links.
    pub fn link(&self, name: &str) -> Result<usize, RobotError> {
        self.index.get(name).copied().ok_or_else(|| RobotError::UnknownLink {
            link: name.to_owned(),
            known: list(self.model.links.iter().map(|l| l.name.clone()), 12),
        })
    }

    /// The name of link `index`.
    pub fn name(&self, index: usize) -> &'a str {
        &self.model.links[index].name
    }

    /// The joints whose parent is link `index`.
    pub fn child_joints(&self, index: usize) -> &[usize] {
        &self.child_joints[index]
    }

    /// The child link of joint `j`.
    fn child_of(&self, j: usize) -> usize {
        self.index[self.model.joints[j].child.as_str()]
    }

    /// Link `start` and every link below it, depth first (children in file order).
    fn below(&self, start: usize) -> impl Iterator<Item = usize> + '_ {
        let mut stack = vec![start];
        std::iter::from_fn(move || {
            let link = stack.pop()?;
            stack.extend(self.child_joints[link].iter().rev().map(|&j| self.child_of(j)));
            Some(link)
        })
    }

    /// Joint indices from `base` down to `tip`.
    pub fn path(&self, base: usize, tip: usize) -> Result<Vec<usize>, RobotError> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(j) = self.parent_joint[link] else {
                return Err(RobotError::NotBelow { base: self.name(base).to_owned(), tip: self.name(tip).to_owned() });
            };
            path.push(j);
            link = self.index[self.model.joints[j].parent.as_str()];
        }
        path.reverse();
        Ok(path)
    }

    /// For each link below `base` reachable without crossing a floating, planar or spherical
    /// joint: (link, degrees of freedom, movable joints) of its path from `base`.
    fn walk(&self, base: usize) -> Vec<(usize, usize, usize)> {
        let mut out = Vec::new();
        let mut stack = vec![(base, 0usize, 0usize)];
        while let Some((link, dofs, movable)) = stack.pop() {
            out.push((link, dofs, movable));
            for &j in self.child_joints[link].iter().rev() {
                let joint = &self.model.joints[j];
                if is_unsupported(joint.joint_type) {
                    continue;
                }
                let m = usize::from(joint.joint_type.is_movable());
                let d = usize::from(joint.joint_type.is_movable() && joint.mimic.is_none());
                stack.push((self.child_of(j), dofs + d, movable + m));
            }
        }
        out
    }

    /// Every valid tip below `base`, sorted by name.
    pub fn tips(&self, base: usize) -> Vec<TipInfo> {
        let mut tips: Vec<TipInfo> = self
            .walk(base)
            .into_iter()
            .filter(|&(link, dofs, _)| link != base && dofs > 0)
            .map(|(link, dofs, _)| TipInfo { link: self.name(link).to_owned(), dofs })
            .collect();
        tips.sort_by(|a, b| a.link.cmp(&b.link));
        tips
    }

    /// The default base: the root, or (when no valid tip hangs below the root, e.g. behind a
    /// floating joint) the first link, breadth first, that has one.
    pub fn default_base(&self) -> usize {
        let mut queue = std::collections::VecDeque::from([self.root]);
        while let Some(link) = queue.pop_front() {
            if self.walk(link).iter().any(|&(_, dofs, _)| dofs > 0) {
                return link;
            }
            queue.extend(self.child_joints[link].iter().map(|&j| self.child_of(j)));
        }
        self.root
    }

    /// The default tip below `base` (module docs).
    pub fn default_tip(&self, base: usize, policy: TipPolicy) -> Result<TipChoice, RobotError> {
        let walk = self.walk(base);
        let leaves: Vec<(usize, usize)> = walk
            .iter()
            .filter(|&&(link, _, movable)| movable > 0 && self.is_walk_leaf(link))
            .map(|&(link, _, movable)| (link, movable))
            .collect();
        let best = leaves.iter().map(|&(_, m)| m).max().unwrap_or(0);
        let mut tied: Vec<usize> = leaves.iter().filter(|&&(_, m)| m == best).map(|&(l, _)| l).collect();
        tied.sort_by(|&a, &b| self.name(a).cmp(self.name(b)));
        let names = |links: &[usize]| links.iter().map(|&l| self.name(l).to_owned()).collect::<Vec<_>>();
        match (tied.as_slice(), policy) {
            ([], _) => Err(self.blocked_below(base)),
            ([one], _) => Ok(TipChoice { tip: self.name(*one).to_owned(), alternatives: Vec::new() }),
            (_, TipPolicy::Strict) => Err(RobotError::AmbiguousTip {
                base: self.name(base).to_owned(),
                count: best,
                candidates: list(names(&tied), 12),
            }),
            (_, TipPolicy::Lenient) => {
                let alternatives = names(&tied);
                let first =
                    *tied.iter().min_by_key(|&&l| (tool_frame_rank(self.name(l)), self.name(l))).unwrap_or(&tied[0]);
                let tip = if tool_frame_rank(self.name(first)) < TOOL_FRAME_NAMES.len() {
                    first
                } else {
                    match self.branch_point(base, first, &tied, &walk) {
                        Some(hand) => self.fixed_tool_frame(hand).unwrap_or(hand),
                        None => first,
                    }
                };
                Ok(TipChoice { tip: self.name(tip).to_owned(), alternatives })
            }
        }
    }

    /// Whether `link` ends every path of [`LinkTree::walk`] through it: it has no children, or
    /// only ones behind floating, planar or spherical joints.
    fn is_walk_leaf(&self, link: usize) -> bool {
        self.child_joints[link].iter().all(|&j| is_unsupported(self.model.joints[j].joint_type))
    }

    /// The best-ranked conventional tool frame ([`TOOL_FRAME_NAMES`]) among the links fixed to
    /// `link` (through fixed joints only), ties by name.
    fn fixed_tool_frame(&self, link: usize) -> Option<usize> {
        let mut fixed = Vec::new();
        let mut stack = vec![link];
        while let Some(at) = stack.pop() {
            for &j in &self.child_joints[at] {
                if self.model.joints[j].joint_type == JointType::Fixed {
                    let child = self.child_of(j);
                    fixed.push(child);
                    stack.push(child);
                }
            }
        }
        fixed
            .into_iter()
            .filter(|&l| tool_frame_rank(self.name(l)) < TOOL_FRAME_NAMES.len())
            .min_by_key(|&l| (tool_frame_rank(self.name(l)), self.name(l)))
    }

    /// Why no chain starts at `base`: a floating, planar or spherical joint in the way (the
    /// first one met, breadth first), or no movable joint at all.
    fn blocked_below(&self, base: usize) -> RobotError {
        let mut queue = std::collections::VecDeque::from([base]);
        while let Some(link) = queue.pop_front() {
            for &j in &self.child_joints[link] {
                let joint = &self.model.joints[j];
                if is_unsupported(joint.joint_type) {
                    return RobotError::UnsupportedJoint { joint: joint.name.clone(), kind: joint.joint_type.name() };
                }
                queue.push_back(self.child_of(j));
            }
        }
        RobotError::ZeroDofChain { base: self.name(base).to_owned(), tip: self.name(base).to_owned() }
    }

    /// The deepest ancestor of `leaf` (below `base`) that is also an ancestor of another of
    /// `tied`, if the chain to it has a degree of freedom.
    fn branch_point(&self, base: usize, leaf: usize, tied: &[usize], walk: &[(usize, usize, usize)]) -> Option<usize> {
        let ancestors = |link: usize| {
            let mut chain = vec![link];
            let mut at = link;
            while at != base {
                let j = self.parent_joint[at]?;
                at = self.index[self.model.joints[j].parent.as_str()];
                chain.push(at);
            }
            Some(chain)
        };
        let mine = ancestors(leaf)?;
        let mut deepest: Option<(usize, usize)> = None; // (depth from base, link)
        for &other in tied.iter().filter(|&&o| o != leaf) {
            let theirs = ancestors(other)?;
            let shared = mine.iter().find(|l| theirs.contains(l))?;
            let depth = mine.len() - mine.iter().position(|l| l == shared)?;
            if deepest.is_none_or(|(d, _)| depth > d) {
                deepest = Some((depth, *shared));
            }
        }
        let (_, link) = deepest?;
        let dofs = walk.iter().find(|&&(l, _, _)| l == link).map_or(0, |&(_, d, _)| d);
        (dofs > 0).then_some(link)
    }
}

#[cfg(test)]
mod tests {
    use super::super::xml::parse;
    use super::*;

    fn revolute(name: &str, parent: &str, child: &str) -> String {
        format!(
            "<joint name='{name}' type='revolute'><parent link='{parent}'/><child link='{child}'/>\
             <axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
        )
    }

    fn fixed(name: &str, parent: &str, child: &str) -> String {
        format!("<joint name='{name}' type='fixed'><parent link='{parent}'/><child link='{child}'/></joint>")
    }

    fn model(links: &[&str], joints: &[String]) -> UrdfModel {
        let links: String = links.iter().map(|l| format!("<link name='{l}'/>")).collect();
        parse(&format!("<robot name='t'>{links}{}</robot>", joints.concat()), "t").unwrap()
    }

    #[test]
    fn a_ur_style_arm_prefers_tool0() {
        let m = model(
            &["base", "l1", "l2", "ee_link", "tool0"],
            &[
                revolute("j1", "base", "l1"),
                revolute("j2", "l1", "l2"),
                fixed("e", "l2", "ee_link"),
                fixed("t", "l2", "tool0"),
            ],
        );
        let tree = LinkTree::new(&m).unwrap();
        let base = tree.link("base").unwrap();
        assert!(matches!(tree.default_tip(base, TipPolicy::Strict), Err(RobotError::AmbiguousTip { count: 2, .. })));
        let choice = tree.default_tip(base, TipPolicy::Lenient).unwrap();
        assert_eq!(choice, TipChoice { tip: "tool0".into(), alternatives: vec!["ee_link".into(), "tool0".into()] });
        let tips: Vec<(String, usize)> = tree.tips(base).into_iter().map(|t| (t.link, t.dofs)).collect();
        assert_eq!(tips, [("ee_link".into(), 2), ("l1".into(), 1), ("l2".into(), 2), ("tool0".into(), 2)]);
    }

    #[test]
    fn fingers_give_their_hand_and_feet_stay_feet() {
        let mut joints = vec![
            revolute("j1", "base", "l1"),
            fixed("h", "l1", "hand"),
            revolute("fl", "hand", "left"),
            revolute("fr", "hand", "right"),
        ];
        let m = model(&["base", "l1", "hand", "left", "right"], &joints);
        let tree = LinkTree::new(&m).unwrap();
        let choice = tree.default_tip(tree.link("base").unwrap(), TipPolicy::Lenient).unwrap();
        assert_eq!(choice.tip, "hand");
        assert_eq!(choice.alternatives, ["left", "right"]);
        // A TCP frame fixed to the hand is the tool.
        joints.push(fixed("t", "hand", "hand_tcp"));
        let m = model(&["base", "l1", "hand", "left", "right", "hand_tcp"], &joints);
        let tree = LinkTree::new(&m).unwrap();
        assert_eq!(tree.default_tip(tree.link("base").unwrap(), TipPolicy::Lenient).unwrap().tip, "hand_tcp");
        // Two legs branch at the body, which has no degree of freedom: the first foot by name.
        let m = model(&["body", "fl", "fr"], &[revolute("a", "body", "fl"), revolute("b", "body", "fr")]);
        let tree = LinkTree::new(&m).unwrap();
        assert_eq!(tree.default_tip(tree.link("body").unwrap(), TipPolicy::Lenient).unwrap().tip, "fl");
    }

    #[test]
    fn a_floating_base_moves_the_default_base_below_it() {
        let m = parse(
            "<robot name='t'><link name='world'/><link name='body'/><link name='arm'/>\
             <joint name='free' type='floating'><parent link='world'/><child link='body'/></joint>\
             <joint name='j' type='revolute'><parent link='body'/><child link='arm'/><limit effort='1' velocity='1'/></joint></robot>",
            "t",
        )
        .unwrap();
        let tree = LinkTree::new(&m).unwrap();
        assert_eq!(tree.name(tree.default_base()), "body");
        assert!(tree.tips(tree.link("world").unwrap()).is_empty());
    }

    #[test]
    fn a_link_whose_only_child_floats_is_a_tip() {
        let m = parse(
            "<robot name='t'><link name='base'/><link name='l1'/><link name='object'/>\
             <joint name='j' type='revolute'><parent link='base'/><child link='l1'/><limit effort='1' velocity='1'/></joint>\
             <joint name='free' type='floating'><parent link='l1'/><child link='object'/></joint></robot>",
            "t",
        )
        .unwrap();
        let tree = LinkTree::new(&m).unwrap();
        assert_eq!(tree.default_tip(tree.link("base").unwrap(), TipPolicy::Strict).unwrap().tip, "l1");
    }

    #[test]
    fn tree_errors() {
        let dup = model(&["a", "a"], &[]);
        assert!(matches!(LinkTree::new(&dup), Err(RobotError::DuplicateName { kind: "link", .. })));
        let cycle = model(&["a", "b", "c"], &[revolute("x", "a", "b"), revolute("y", "c", "c")]);
        assert!(matches!(
            LinkTree::new(&cycle),
            Err(RobotError::MultipleParents { .. }) | Err(RobotError::Roots { .. })
        ));
        let loop2 = model(&["r", "b", "c"], &[revolute("x", "b", "c"), revolute("y", "c", "b")]);
        assert!(matches!(LinkTree::new(&loop2), Err(RobotError::Roots { .. })));
        let missing = model(&["a"], &[revolute("x", "a", "ghost")]);
        assert!(matches!(LinkTree::new(&missing), Err(RobotError::MissingLink { .. })));
    }
}

"""Reference Jacobians of real robot descriptions, computed by Pinocchio (urdfdom's parser).

Writes tests/data/pinocchio_real_robots.json, which tests/real_robots.rs compares jaclab with.
Not run by CI (Pinocchio is a large install); run it again when the chains below change:

    python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin==3.* example-robot-data==6.0.0
    /tmp/pin/bin/python tests/reference/pinocchio_real_robots.py ROBOTS_DIR

ROBOTS_DIR is example-robot-data's `robots` folder (tests/fetch-descriptions.sh unpacks it
into target/robot-descriptions/). Each chain runs from the URDF's root link (Pinocchio's world
for a fixed-base model) to a tip; joints off the chain stay at zero, as in jaclab.
"""

import json
import math
import random
import sys

import numpy as np
import pinocchio as pin

CHAINS = [
    ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("ur_description/urdf/ur10_robot.urdf", "ee_link"),
    ("panda_description/urdf/panda.urdf", "panda_hand_tcp"),
    ("kinova_description/robots/kinova.urdf", "j2s6s200_end_effector"),
    ("xarm_description/urdf/xarm7.urdf", "link_eef"),
    ("baxter_description/urdf/baxter.urdf", "left_gripper"),
    ("icub_description/robots/icub.urdf", "l_hand_dh_frame"),
    ("romeo_description/urdf/romeo_laas_small.urdf", "LArm_effector"),
    ("so_arm_description/urdf/so101.urdf", "gripper_frame_link"),
    ("z1_description/urdf/z1.urdf", "gripperMover"),
]


def chain_joints(model, frame_id):
    """Joint ids from the root to the frame, root first."""
    ids = []
    j = model.frames[frame_id].parentJoint
    while j > 0:
        ids.append(j)
        j = model.parents[j]
    return list(reversed(ids))


def main(root):
    rng = random.Random(8)
    out = []
    for urdf, tip in CHAINS:
        model = pin.buildModelFromUrdf(f"{root}/{urdf}")
        data = model.createData()
        fid = model.getFrameId(tip)
        if fid >= model.nframes:
            raise SystemExit(f"{urdf}: no frame {tip}")
        joints = [j for j in chain_joints(model, fid) if model.joints[j].nv == 1]
        for _ in range(3):
            q = pin.neutral(model)
            values = []
            for j in joints:
                lo = model.lowerPositionLimit[model.joints[j].idx_q]
                hi = model.upperPositionLimit[model.joints[j].idx_q]
                if model.joints[j].nq == 2:  # continuous: (cos, sin)
                    a = rng.uniform(-math.pi, math.pi)
                    q[model.joints[j].idx_q : model.joints[j].idx_q + 2] = [math.cos(a), math.sin(a)]
                else:
                    lo, hi = (max(lo, -math.pi), min(hi, math.pi)) if hi > lo else (-math.pi, math.pi)
                    a = rng.uniform(lo, hi)
                    q[model.joints[j].idx_q] = a
                values.append(a)
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            jac = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            columns = [model.joints[j].idx_v for j in joints]
            jac = jac[:, columns]
            pose = data.oMf[fid].homogeneous
            out.append({
                "urdf": urdf,
                "tip": tip,
                "joints": [model.names[j] for j in joints],
                "q": values,
                "geometric_jacobian": [[float(x) for x in row] for row in np.asarray(jac)],
                "base_from_tool": [[float(x) for x in row] for row in np.asarray(pose)],
            })
    json.dump({"source": f"pinocchio {pin.__version__}, LOCAL_WORLD_ALIGNED frame Jacobians", "chains": out},
              sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(sys.argv[1])

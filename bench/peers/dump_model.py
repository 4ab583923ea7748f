"""Parses models/kinova_gen3.urdf with Pinocchio's own URDF parser (Python bindings of pin) and
writes the resulting model as plain numbers for pinocchio_bench.cpp, which rebuilds exactly that
Model header-only (linking the C++ parser library across compile flags is not ABI-safe).
continuous joints are made revolute with wide limits (one angle each, nq = nv = 7, as frenet).
Usage: python dump_model.py URDF OUT"""
import re, sys
import pinocchio as pin

text = open(sys.argv[1]).read()
text = re.sub(r'type="continuous"', 'type="revolute"', text)
text = re.sub(r'(<joint name="[^"]*" type="revolute">(?:(?!</joint>).)*?<limit )(?![^>]*lower)',
              r'\1lower="-1000" upper="1000" ', text, flags=re.S)
model = pin.buildModelFromXML(text)
assert model.nq == model.nv, (model.nq, model.nv)
out = open(sys.argv[2], "w")
out.write(f"{model.njoints - 1}\n")
for j in range(1, model.njoints):
    jm = model.joints[j]
    M = model.jointPlacements[j]
    I = model.inertias[j]
    out.write(f"{jm.shortname()} {model.parents[j]} "
              + " ".join(repr(float(x)) for x in M.rotation.flatten()) + " "
              + " ".join(repr(float(x)) for x in M.translation) + " "
              + repr(float(I.mass)) + " " + " ".join(repr(float(x)) for x in I.lever) + " "
              + " ".join(repr(float(x)) for x in I.inertia.flatten()) + "\n")
f = model.frames[model.getFrameId("end_effector_link")]
out.write(f"{f.parentJoint} " + " ".join(repr(float(x)) for x in f.placement.rotation.flatten()) + " "
          + " ".join(repr(float(x)) for x in f.placement.translation) + "\n")

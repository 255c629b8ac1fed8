"""Perception for the tabletop world: depth -> point cloud -> Table I features of the concept-web paper.

- :mod:`.pointcloud`: back-projection with camera intrinsics, table-plane removal (seeded numpy RANSAC),
  segmentation (instance labels or open3d DBSCAN), normals (open3d);
- :mod:`.shape_index`: signed principal curvatures from local quadric fits -> shape index;
- :mod:`.visual`: the 66 visual features and the whole frame pipeline;
- :mod:`.stacks`: splitting an object resting on another's flat top out of one DBSCAN segment;
- :mod:`.convexity`: splitting one DBSCAN segment at its concave boundaries (touching objects, a ball in a cup);
- :mod:`.amodal`: joining the segments that are pieces of one object (both sides of an occluder, a handle);
- :mod:`.spheres`: cutting a ball out of a segment it shares (a ball in a cup, on a plate, against a neighbour);
- :mod:`.cylinders`: cutting an upright cylinder or cup out of a segment it shares (beside a box, in a stack);
- :mod:`.rims`: cutting an open cup out from under what rests on its rim (a tool laid across it, a box on it);
- :mod:`.plates`: cutting a plate out of what touches or rests on it (a tool beside it or across it, a box);
- :mod:`.seams`: cutting what rests on a flat-walled object where its walls end (a box on a square cup, a ball in one);
- :mod:`.shape_fit`: what the two cuts share (votes, the least-squares fit, inliers, azimuth spreads);
- :mod:`.hulls`: whether points lie within a footprint's convex hull (the stack split, the concave split, the join);
- :mod:`.audio`: MFCC (numpy/scipy) and the 13 max−min audio features;
- :mod:`.haptic`: the six statistics of a haptic or proprioceptive trace.

open3d is imported lazily, inside the functions that need it.
"""

"""Test helpers shared by the suite: frames (GL vs ray-traced), DE421, lighting cases, the extension smoke script."""

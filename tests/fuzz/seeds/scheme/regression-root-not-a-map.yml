%YAML:1.0
---
# The iBUG / 300-W 68-point order (Sagonas et al. 2013), 0-based, with the paper's Table%YAML: 1 FAP
# groups extended by three (ids 6-8): the mouth's other points in x (MWO), the lower jaw in y
# (MNSO,1 for open mouths) and the bro.0
---
# The XM2VTS ws/  i
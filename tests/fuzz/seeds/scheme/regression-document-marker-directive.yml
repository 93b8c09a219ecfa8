%YAML:1.0
---%YAML:1.0
-
--
# The XM2VTS / Stasm 68-p#W 68oi-pon
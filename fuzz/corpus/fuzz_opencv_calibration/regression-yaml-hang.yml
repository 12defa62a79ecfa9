%YAML:1.0
---ŠimL:1.0
-Ê--Šimaa%YAML:1.0
---ŠimL:1.0
---Šige
# 20 % of V2V messages lost (hashed, deterministic per seed).
v2v:
  loss: 0.2

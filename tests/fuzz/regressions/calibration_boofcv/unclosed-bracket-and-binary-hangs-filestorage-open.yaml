![ In:
    BeginÜa
  Foc -0.362536?8217®32833
    -ûf
lte:
  pin#
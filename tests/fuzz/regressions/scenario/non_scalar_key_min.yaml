name: x
duration_s: 1
[1]: 2

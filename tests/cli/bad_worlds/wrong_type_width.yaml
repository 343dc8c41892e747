arena:
  width: ten
  height: 10

name: t
arenas: {width: 10, height: 10}

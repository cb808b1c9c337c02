# expect: 2 components
name: smoke
description: nothing to run

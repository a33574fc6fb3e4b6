from hom.sweep import main

raise SystemExit(main())

from hom.cli import main

raise SystemExit(main())

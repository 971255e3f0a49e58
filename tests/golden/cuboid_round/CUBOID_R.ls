/PROG  CUBOID_R
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "ARIE convex_poly";
PROG_SIZE	= 0;
CREATE		= DATE 26-01-01  TIME 00:00:00;
MODIFIED	= DATE 26-01-01  TIME 00:00:00;
FILE_NAME	= ;
VERSION		= 0;
LINE_COUNT	= 51;
MEMORY_SIZE	= 0;
PROTECT		= READ_WRITE;
TCD:  STACK_SIZE	= 0,
      TASK_PRIORITY	= 50,
      TIME_SLICE	= 0,
      BUSY_LAMP_OFF	= 0,
      ABORT_REQUEST	= 0,
      PAUSE_REQUEST	= 0;
DEFAULT_GROUP	= 1,*,*,*,*;
CONTROL_CODE	= 00000000 00000000;
/MN
   1:  !ARIE convex_polygon insert ;
   2:  UFRAME_NUM=1 ;
   3:  UTOOL_NUM=1 ;
   4:  R[150]=0 ;
   5:  !approach above the hole ;
   6:L P[1] 100mm/sec FINE ;
   7:  !tilt 19.2 deg about x ;
   8:L P[2] 10mm/sec FINE ;
   9:  !slow down 5 mm above ;
  10:L P[3] 100mm/sec FINE ;
  11:  !soft float on ;
  12:  !float x,y,z cap 20 N ;
  13:  SOFTFLOAT[1] ;
  14:  !stage 1: push to stable point ;
  15:L P[4] 2mm/sec FINE ;
  16:  !yaw align +-1.5 deg ;
  17:L P[5] 2mm/sec FINE ;
  18:L P[6] 2mm/sec FINE ;
  19:L P[4] 2mm/sec FINE ;
  20:  !stage 1: rotate back to 0.0 ;
  21:L P[7] 2mm/sec FINE ;
  22:L P[8] 2mm/sec FINE ;
  23:L P[9] 2mm/sec FINE ;
  24:L P[10] 2mm/sec FINE ;
  25:L P[11] 2mm/sec FINE ;
  26:L P[12] 2mm/sec FINE ;
  27:L P[13] 2mm/sec FINE ;
  28:L P[14] 2mm/sec FINE ;
  29:L P[15] 2mm/sec FINE ;
  30:L P[16] 2mm/sec FINE ;
  31:  !depth check 20.0 mm ;
  32:  FOLLOW UP ;
  33:  PR[90]=LPOS ;
  34:  R[151]=PR[90,3]+20.000 ;
  35:  R[151]=(ABS[R[151]]) ;
  36:  IF R[151]>0.500,JMP LBL[90] ;
  37:  !soft float off ;
  38:  SOFTFLOAT END ;
  39:  R[150]=1 ;
  40:  END ;
  41:  LBL[90:ARIE FAILED] ;
  42:  !error: stop condition failed ;
  43:  FOLLOW UP ;
  44:  SOFTFLOAT END ;
  45:  PR[90]=LPOS ;
  46:  PR[90,3]=PR[90,3]+30.000 ;
  47:L PR[90] 10mm/sec FINE ;
  48:L P[1] 20mm/sec FINE ;
  49:  R[150]=2 ;
  50:  MESSAGE[ARIE INSERT FAILED] ;
  51:  ABORT ;
/POS
P[1]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =    -1.345  mm,	Y =     -.054  mm,	Z =    50.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =    15.000 deg
};
P[2]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =    -1.345  mm,	Y =     -.054  mm,	Z =    50.000  mm,
	W =    18.591 deg,	P =    -4.883 deg,	R =    14.200 deg
};
P[3]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =    -1.345  mm,	Y =     -.054  mm,	Z =     6.407  mm,
	W =    18.591 deg,	P =    -4.883 deg,	R =    14.200 deg
};
P[4]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.071  mm,	Y =      .469  mm,	Z =    -1.911  mm,
	W =    18.591 deg,	P =    -4.883 deg,	R =    14.200 deg
};
P[5]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.071  mm,	Y =      .469  mm,	Z =    -1.911  mm,
	W =    18.463 deg,	P =    -5.359 deg,	R =    15.628 deg
};
P[6]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.071  mm,	Y =      .469  mm,	Z =    -1.911  mm,
	W =    18.706 deg,	P =    -4.403 deg,	R =    12.774 deg
};
P[7]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.075  mm,	Y =      .467  mm,	Z =    -2.008  mm,
	W =    16.724 deg,	P =    -4.409 deg,	R =    14.352 deg
};
P[8]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.048  mm,	Y =      .364  mm,	Z =    -2.064  mm,
	W =    14.860 deg,	P =    -3.931 deg,	R =    14.487 deg
};
P[9]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.040  mm,	Y =      .266  mm,	Z =    -2.064  mm,
	W =    12.997 deg,	P =    -3.449 deg,	R =    14.607 deg
};
P[10]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.006  mm,	Y =      .196  mm,	Z =    -2.064  mm,
	W =    11.137 deg,	P =    -2.963 deg,	R =    14.711 deg
};
P[11]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .010  mm,	Y =      .146  mm,	Z =    -2.064  mm,
	W =     9.278 deg,	P =    -2.474 deg,	R =    14.799 deg
};
P[12]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .024  mm,	Y =      .111  mm,	Z =    -2.064  mm,
	W =     7.421 deg,	P =    -1.982 deg,	R =    14.871 deg
};
P[13]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .018  mm,	Y =      .083  mm,	Z =    -2.064  mm,
	W =     5.565 deg,	P =    -1.488 deg,	R =    14.928 deg
};
P[14]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .012  mm,	Y =      .056  mm,	Z =    -2.064  mm,
	W =     3.709 deg,	P =     -.993 deg,	R =    14.968 deg
};
P[15]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .006  mm,	Y =      .028  mm,	Z =    -2.064  mm,
	W =     1.855 deg,	P =     -.497 deg,	R =    14.992 deg
};
P[16]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .000  mm,	Y =      .000  mm,	Z =   -20.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =    15.000 deg
};
/END

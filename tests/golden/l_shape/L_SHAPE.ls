/PROG  L_SHAPE
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "ARIE nonconvex_s";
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
   1:  !ARIE nonconvex_subspace inser ;
   2:  UFRAME_NUM=1 ;
   3:  UTOOL_NUM=1 ;
   4:  R[150]=0 ;
   5:  !approach above the hole ;
   6:L P[1] 100mm/sec FINE ;
   7:  !tilt 19.2 deg about y ;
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
	X =    -2.270  mm,	Y =      .792  mm,	Z =    50.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
P[2]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =    -2.270  mm,	Y =      .792  mm,	Z =    50.000  mm,
	W =      .000 deg,	P =    19.199 deg,	R =      .000 deg
};
P[3]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =    -2.270  mm,	Y =      .792  mm,	Z =     7.830  mm,
	W =      .000 deg,	P =    19.199 deg,	R =      .000 deg
};
P[4]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.070  mm,	Y =      .012  mm,	Z =      .052  mm,
	W =      .000 deg,	P =    19.199 deg,	R =      .000 deg
};
P[5]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.070  mm,	Y =      .012  mm,	Z =      .052  mm,
	W =      .522 deg,	P =    19.192 deg,	R =     1.588 deg
};
P[6]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.070  mm,	Y =      .012  mm,	Z =      .052  mm,
	W =     -.522 deg,	P =    19.192 deg,	R =    -1.588 deg
};
P[7]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.047  mm,	Y =      .012  mm,	Z =     -.067  mm,
	W =      .000 deg,	P =    17.279 deg,	R =      .000 deg
};
P[8]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.024  mm,	Y =      .012  mm,	Z =     -.183  mm,
	W =      .000 deg,	P =    15.359 deg,	R =      .000 deg
};
P[9]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.004  mm,	Y =      .012  mm,	Z =     -.294  mm,
	W =      .000 deg,	P =    13.439 deg,	R =      .000 deg
};
P[10]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .001  mm,	Y =      .002  mm,	Z =     -.438  mm,
	W =      .000 deg,	P =    11.520 deg,	R =      .000 deg
};
P[11]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.023  mm,	Y =     -.005  mm,	Z =     -.755  mm,
	W =      .000 deg,	P =     9.600 deg,	R =      .000 deg
};
P[12]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.033  mm,	Y =      .003  mm,	Z =    -1.135  mm,
	W =      .000 deg,	P =     7.680 deg,	R =      .000 deg
};
P[13]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.046  mm,	Y =      .000  mm,	Z =    -1.636  mm,
	W =      .000 deg,	P =     5.760 deg,	R =      .000 deg
};
P[14]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.031  mm,	Y =      .000  mm,	Z =    -1.636  mm,
	W =      .000 deg,	P =     3.840 deg,	R =      .000 deg
};
P[15]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.015  mm,	Y =      .000  mm,	Z =    -1.636  mm,
	W =      .000 deg,	P =     1.920 deg,	R =      .000 deg
};
P[16]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .000  mm,	Y =      .000  mm,	Z =   -20.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
/END

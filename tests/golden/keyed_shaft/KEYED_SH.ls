/PROG  KEYED_SH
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
   7:  !tilt 19.2 deg about h30 ;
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
	X =     -.807  mm,	Y =      .217  mm,	Z =    50.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
P[2]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.807  mm,	Y =      .217  mm,	Z =    50.000  mm,
	W =    16.782 deg,	P =     9.464 deg,	R =     1.399 deg
};
P[3]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.807  mm,	Y =      .217  mm,	Z =     6.974  mm,
	W =    16.782 deg,	P =     9.464 deg,	R =     1.399 deg
};
P[4]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.187  mm,	Y =      .194  mm,	Z =     -.862  mm,
	W =    16.782 deg,	P =     9.464 deg,	R =     1.399 deg
};
P[5]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.187  mm,	Y =      .194  mm,	Z =     -.862  mm,
	W =    17.015 deg,	P =     9.028 deg,	R =     2.853 deg
};
P[6]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.187  mm,	Y =      .194  mm,	Z =     -.862  mm,
	W =    16.537 deg,	P =     9.894 deg,	R =     -.059 deg
};
P[7]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.154  mm,	Y =      .147  mm,	Z =     -.886  mm,
	W =    15.077 deg,	P =     8.541 deg,	R =     1.132 deg
};
P[8]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.110  mm,	Y =      .112  mm,	Z =     -.914  mm,
	W =    13.381 deg,	P =     7.610 deg,	R =      .894 deg
};
P[9]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.090  mm,	Y =      .072  mm,	Z =     -.936  mm,
	W =    11.692 deg,	P =     6.673 deg,	R =      .684 deg
};
P[10]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.071  mm,	Y =      .039  mm,	Z =     -.952  mm,
	W =    10.010 deg,	P =     5.731 deg,	R =      .502 deg
};
P[11]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.044  mm,	Y =      .037  mm,	Z =    -1.102  mm,
	W =     8.333 deg,	P =     4.783 deg,	R =      .349 deg
};
P[12]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.040  mm,	Y =      .039  mm,	Z =    -1.359  mm,
	W =     6.661 deg,	P =     3.831 deg,	R =      .223 deg
};
P[13]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.037  mm,	Y =      .041  mm,	Z =    -1.719  mm,
	W =     4.992 deg,	P =     2.876 deg,	R =      .125 deg
};
P[14]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.025  mm,	Y =      .027  mm,	Z =    -1.719  mm,
	W =     3.327 deg,	P =     1.919 deg,	R =      .056 deg
};
P[15]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.012  mm,	Y =      .014  mm,	Z =    -1.719  mm,
	W =     1.663 deg,	P =      .960 deg,	R =      .014 deg
};
P[16]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .000  mm,	Y =      .000  mm,	Z =   -20.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
/END

/PROG  TRIANGLE
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "ARIE convex_poly";
PROG_SIZE	= 0;
CREATE		= DATE 26-01-01  TIME 00:00:00;
MODIFIED	= DATE 26-01-01  TIME 00:00:00;
FILE_NAME	= ;
VERSION		= 0;
LINE_COUNT	= 94;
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
  11:  !yaw probe at +-19.2 deg ;
  12:  !probe 1: corner into corner ;
  13:L P[4] 10mm/sec FINE ;
  14:  PR[91]=JPOS ;
  15:  SOFTFLOAT[2] ;
  16:L P[5] 2mm/sec FINE ;
  17:  WAIT 4.00(sec) ;
  18:  FOLLOW UP ;
  19:  PR[90]=JPOS ;
  20:  R[153]=PR[91,6]-PR[90,6] ;
  21:  IF (R[153]>180) THEN ;
  22:  R[153]=R[153]-360 ;
  23:  ENDIF ;
  24:  R[153]=R[153]+360 ;
  25:  IF (R[153]>180) THEN ;
  26:  R[153]=R[153]-360 ;
  27:  ENDIF ;
  28:  R[153]=R[153]+5.808 ;
  29:  SOFTFLOAT END ;
  30:L P[4] 10mm/sec FINE ;
  31:  !probe 2: corner into corner ;
  32:L P[6] 10mm/sec FINE ;
  33:  PR[91]=JPOS ;
  34:  SOFTFLOAT[2] ;
  35:L P[7] 2mm/sec FINE ;
  36:  WAIT 4.00(sec) ;
  37:  FOLLOW UP ;
  38:  PR[90]=JPOS ;
  39:  R[154]=PR[91,6]-PR[90,6] ;
  40:  IF (R[154]>180) THEN ;
  41:  R[154]=R[154]-360 ;
  42:  ENDIF ;
  43:  R[154]=R[154]+360 ;
  44:  IF (R[154]>180) THEN ;
  45:  R[154]=R[154]-360 ;
  46:  ENDIF ;
  47:  R[154]=R[154]-5.808 ;
  48:  SOFTFLOAT END ;
  49:L P[6] 10mm/sec FINE ;
  50:  R[152]=R[153] ;
  51:  R[152]=R[152]+R[154] ;
  52:  R[152]=R[152]/2 ;
  53:  PR[92]=LPOS ;
  54:  PR[92]=PR[92]-PR[92] ;
  55:  PR[92,6]=R[152] ;
  56:  !back above the push, yaw kept ;
  57:L P[8] 10mm/sec FINE Tool_Offset,PR[92] ;
  58:  !soft float on ;
  59:  !float x,y,z cap 20 N ;
  60:  SOFTFLOAT[1] ;
  61:  !stage 1: push to stable point ;
  62:L P[9] 2mm/sec FINE Tool_Offset,PR[92] ;
  63:  !stage 1: rotate back to 0.0 ;
  64:L P[10] 2mm/sec FINE Tool_Offset,PR[92] ;
  65:L P[11] 2mm/sec FINE Tool_Offset,PR[92] ;
  66:L P[12] 2mm/sec FINE Tool_Offset,PR[92] ;
  67:L P[13] 2mm/sec FINE Tool_Offset,PR[92] ;
  68:L P[14] 2mm/sec FINE Tool_Offset,PR[92] ;
  69:L P[15] 2mm/sec FINE Tool_Offset,PR[92] ;
  70:L P[16] 2mm/sec FINE Tool_Offset,PR[92] ;
  71:L P[17] 2mm/sec FINE Tool_Offset,PR[92] ;
  72:L P[18] 2mm/sec FINE Tool_Offset,PR[92] ;
  73:L P[19] 2mm/sec FINE Tool_Offset,PR[92] ;
  74:  !depth check 20.0 mm ;
  75:  FOLLOW UP ;
  76:  PR[90]=LPOS ;
  77:  R[151]=PR[90,3]+20.000 ;
  78:  R[151]=(ABS[R[151]]) ;
  79:  IF R[151]>0.500,JMP LBL[90] ;
  80:  !soft float off ;
  81:  SOFTFLOAT END ;
  82:  R[150]=1 ;
  83:  END ;
  84:  LBL[90:ARIE FAILED] ;
  85:  !error: stop condition failed ;
  86:  FOLLOW UP ;
  87:  SOFTFLOAT END ;
  88:  PR[90]=LPOS ;
  89:  PR[90,3]=PR[90,3]+30.000 ;
  90:L PR[90] 10mm/sec FINE ;
  91:L P[1] 20mm/sec FINE ;
  92:  R[150]=2 ;
  93:  MESSAGE[ARIE INSERT FAILED] ;
  94:  ABORT ;
/POS
P[1]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .928  mm,	Y =     2.972  mm,	Z =    50.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
P[2]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .928  mm,	Y =     2.972  mm,	Z =    50.000  mm,
	W =    19.199 deg,	P =      .000 deg,	R =      .000 deg
};
P[3]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .928  mm,	Y =     2.972  mm,	Z =     6.974  mm,
	W =    19.199 deg,	P =      .000 deg,	R =      .000 deg
};
P[4]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     1.359  mm,	Y =    -2.770  mm,	Z =     6.974  mm,
	W =   -19.108 deg,	P =     1.907 deg,	R =     5.487 deg
};
P[5]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .532  mm,	Y =     -.824  mm,	Z =     -.713  mm,
	W =   -19.108 deg,	P =     1.907 deg,	R =     5.487 deg
};
P[6]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     1.359  mm,	Y =     2.770  mm,	Z =     6.974  mm,
	W =    19.108 deg,	P =     1.907 deg,	R =    -5.487 deg
};
P[7]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .532  mm,	Y =      .824  mm,	Z =     -.713  mm,
	W =    19.108 deg,	P =     1.907 deg,	R =    -5.487 deg
};
P[8]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .928  mm,	Y =     2.972  mm,	Z =     6.974  mm,
	W =    19.199 deg,	P =      .023 deg,	R =     -.065 deg
};
P[9]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .240  mm,	Z =     -.974  mm,
	W =    19.199 deg,	P =      .023 deg,	R =     -.065 deg
};
P[10]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .175  mm,	Z =     -.987  mm,
	W =    17.279 deg,	P =      .021 deg,	R =     -.066 deg
};
P[11]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .117  mm,	Z =     -.996  mm,
	W =    15.359 deg,	P =      .018 deg,	R =     -.067 deg
};
P[12]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .104  mm,	Z =    -1.164  mm,
	W =    13.439 deg,	P =      .016 deg,	R =     -.067 deg
};
P[13]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .104  mm,	Z =    -1.417  mm,
	W =    11.520 deg,	P =      .014 deg,	R =     -.068 deg
};
P[14]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .104  mm,	Z =    -1.728  mm,
	W =     9.600 deg,	P =      .012 deg,	R =     -.068 deg
};
P[15]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.051  mm,	Y =      .104  mm,	Z =    -2.142  mm,
	W =     7.680 deg,	P =      .009 deg,	R =     -.068 deg
};
P[16]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.038  mm,	Y =      .078  mm,	Z =    -2.142  mm,
	W =     5.760 deg,	P =      .007 deg,	R =     -.069 deg
};
P[17]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.025  mm,	Y =      .052  mm,	Z =    -2.142  mm,
	W =     3.840 deg,	P =      .005 deg,	R =     -.069 deg
};
P[18]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.013  mm,	Y =      .026  mm,	Z =    -2.142  mm,
	W =     1.920 deg,	P =      .002 deg,	R =     -.069 deg
};
P[19]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .000  mm,	Y =      .000  mm,	Z =   -20.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =     -.069 deg
};
/END
